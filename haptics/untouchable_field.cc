#include "haptics/untouchable_field.h"

#include <algorithm>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hapnav::haptics {

int UntouchableField::AddObject(std::shared_ptr<const DistanceField> field, std::string name) {
  if (!field) throw std::invalid_argument("UntouchableField::AddObject: field of '" + name + "' is null");
  // Reserve first so that a failure leaves the field unchanged; the push_backs cannot throw.
  const std::size_t n = fields_.size() + 1;
  fields_.reserve(n);
  names_.reserve(n);
  slot_of_.reserve(n);
  marked_.reserve(n);
  added_shape_.reserve(n);
  added_shape_.push_back(field->state().shape);
  fields_.push_back(std::move(field));
  names_.push_back(std::move(name));
  slot_of_.push_back(-1);
  marked_.push_back(-1);  // capacity for every object marked at once
  lipschitz_ = std::max(lipschitz_, fields_.back()->lipschitz_bound());
  level_tolerance_m_ = std::max(level_tolerance_m_, fields_.back()->level_tolerance_m());
  revision_.Renew();
  return static_cast<int>(fields_.size()) - 1;
}

void UntouchableField::CheckIndex(const char* function, int index) const {
  if (index < 0 || index >= object_count()) {
    throw std::out_of_range(std::string("UntouchableField::") + function + ": object index " + std::to_string(index) +
                            " is out of range (object count " + std::to_string(object_count()) + ")");
  }
}

void UntouchableField::Mark(int index) {
  CheckIndex("Mark", index);
  if (slot_of_[index] >= 0) return;
  slot_of_[index] = marked_count_;
  marked_[marked_count_++] = index;
  revision_.Renew();
}

void UntouchableField::Release(int index) {
  CheckIndex("Release", index);
  const int slot = slot_of_[index];
  if (slot < 0) return;
  const int last = marked_[--marked_count_];
  marked_[slot] = last;
  slot_of_[last] = slot;
  slot_of_[index] = -1;
  revision_.Renew();
}

bool UntouchableField::Toggle(int index) {
  CheckIndex("Toggle", index);
  if (slot_of_[index] >= 0) {
    Release(index);
    return false;
  }
  Mark(index);
  return true;
}

bool UntouchableField::IsMarked(int index) const {
  CheckIndex("IsMarked", index);
  return slot_of_[index] >= 0;
}

const std::string& UntouchableField::name(int index) const {
  CheckIndex("name", index);
  return names_[index];
}

const DistanceField& UntouchableField::field(int index) const {
  CheckIndex("field", index);
  return *fields_[index];
}

FieldSample UntouchableField::Evaluate(const Vec3& p_W) const noexcept {
  if (marked_count_ == 1) return fields_[marked_[0]]->Evaluate(p_W);  // the common case, no copies
  FieldSample best{std::numeric_limits<double>::infinity(), Vec3::Zero(), true};
  int best_index = std::numeric_limits<int>::max();
  for (int s = 0; s < marked_count_; ++s) {
    const int index = marked_[s];
    const FieldSample sample = fields_[index]->Evaluate(p_W);
    if (std::isnan(sample.phi_m)) return sample;  // propagate a non-finite query
    if (sample.phi_m < best.phi_m || (sample.phi_m == best.phi_m && index < best_index)) {
      best = sample;
      best_index = index;
    }
  }
  return best;
}

double UntouchableField::Phi(const Vec3& p_W) const noexcept {
  if (marked_count_ == 1) return fields_[marked_[0]]->Phi(p_W);
  double best = std::numeric_limits<double>::infinity();
  int best_index = std::numeric_limits<int>::max();
  for (int s = 0; s < marked_count_; ++s) {
    const int index = marked_[s];
    const double phi = fields_[index]->Phi(p_W);
    if (std::isnan(phi)) return phi;
    if (phi < best || (phi == best && index < best_index)) {
      best = phi;
      best_index = index;
    }
  }
  return best;
}

void UntouchableField::EvaluateMany(const Vec3* p_W, int n, FieldSample* out) const noexcept {
  if (marked_count_ == 1) {
    fields_[marked_[0]]->EvaluateMany(p_W, n, out);
    return;
  }
  for (int first = 0; first < n; first += kChunk) {
    const int count = std::min(kChunk, n - first);
    FieldSample* best = out + first;
    int best_index[kChunk];
    bool nan[kChunk];
    for (int m = 0; m < count; ++m) {
      best[m] = FieldSample{std::numeric_limits<double>::infinity(), Vec3::Zero(), true};
      best_index[m] = std::numeric_limits<int>::max();
      nan[m] = false;
    }
    FieldSample sample[kChunk];
    for (int s = 0; s < marked_count_; ++s) {
      const int index = marked_[s];
      fields_[index]->EvaluateMany(p_W + first, count, sample);
      for (int m = 0; m < count; ++m) {
        if (nan[m]) continue;  // Evaluate returns the first NaN sample in marking order
        if (std::isnan(sample[m].phi_m)) {
          best[m] = sample[m];
          nan[m] = true;
        } else if (sample[m].phi_m < best[m].phi_m || (sample[m].phi_m == best[m].phi_m && index < best_index[m])) {
          best[m] = sample[m];
          best_index[m] = index;
        }
      }
    }
  }
}

void UntouchableField::PhiMany(const Vec3* p_W, int n, double* phi_m) const noexcept {
  if (marked_count_ == 1) {
    fields_[marked_[0]]->PhiMany(p_W, n, phi_m);
    return;
  }
  for (int first = 0; first < n; first += kChunk) {
    const int count = std::min(kChunk, n - first);
    double* best = phi_m + first;
    bool nan[kChunk];
    for (int m = 0; m < count; ++m) {
      best[m] = std::numeric_limits<double>::infinity();
      nan[m] = false;
    }
    int best_index[kChunk];
    for (int m = 0; m < count; ++m) best_index[m] = std::numeric_limits<int>::max();
    double phi[kChunk];
    for (int s = 0; s < marked_count_; ++s) {
      const int index = marked_[s];
      fields_[index]->PhiMany(p_W + first, count, phi);
      for (int m = 0; m < count; ++m) {
        if (nan[m]) continue;
        if (std::isnan(phi[m])) {
          best[m] = phi[m];
          nan[m] = true;
        } else if (phi[m] < best[m] || (phi[m] == best[m] && index < best_index[m])) {
          best[m] = phi[m];
          best_index[m] = index;
        }
      }
    }
  }
}

FieldState UntouchableField::state() const noexcept {
  if (marked_count_ == 0) return {revision_.value(), Pose::Identity()};
  const FieldState first = fields_[marked_[0]]->state();
  for (int k = 0; k < marked_count_; ++k) {
    const int index = marked_[k];
    const FieldState s = k == 0 ? first : fields_[index]->state();
    if (s.shape == 0 || s.shape != added_shape_[index] || !(s.X_WO.matrix() == first.X_WO.matrix())) return {};
  }
  return {revision_.value(), first.X_WO};
}

double UntouchableField::lower_bound_floor_m() const noexcept {
  double floor = std::numeric_limits<double>::infinity();
  for (int k = 0; k < marked_count_; ++k) floor = std::min(floor, fields_[marked_[k]]->lower_bound_floor_m());
  return floor;
}

}  // namespace hapnav::haptics
