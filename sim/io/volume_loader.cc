#include "sim/io/volume_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <type_traits>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "sim/common/input_file.h"
#include "sim/common/memory_budget.h"
#include "sim/io/nifti2_reader.h"

// ITK 5.2 (Debian) bundles its own Eigen 3.3 under the same include guards as the system Eigen
// 3.4 that hapnav's headers include first; make ITK use the system Eigen in this file.
#define ITK_USE_SYSTEM_EIGEN
#include "itkImageIOBase.h"
#include "itkMetaDataObject.h"
#include "itkMetaImageIO.h"
#include "itkNiftiImageIO.h"
#include "itkNrrdImageIO.h"

namespace hapnav::sim {
namespace {

using haptics::Label;

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& reason) {
  throw VolumeLoadError(path, reason);
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// ITK's description of an exception without the object's address ("NrrdImageIO(0x55d0…): "),
// which differs from run to run: the same bad file gives the same message every time.
std::string ItkReason(const itk::ExceptionObject& e) {
  std::string text = e.GetDescription();
  for (std::size_t open = text.find("(0x"); open != std::string::npos; open = text.find("(0x", open)) {
    const std::size_t close = text.find(')', open);
    if (close == std::string::npos) break;
    text.erase(open, close - open + 1);
  }
  return text;
}

// The ITK reader that recognises the file (by content and extension), or null.
itk::ImageIOBase::Pointer FindReader(const std::filesystem::path& path, std::string* format) {
  const std::string name = path.string();
  const std::pair<itk::ImageIOBase::Pointer, const char*> candidates[] = {
      {itk::NrrdImageIO::New().GetPointer(), "nrrd"},
      {itk::NiftiImageIO::New().GetPointer(), "nifti"},
      {itk::MetaImageIO::New().GetPointer(), "metaimage"},
  };
  for (const auto& [io, fmt] : candidates) {
    if (io->CanReadFile(name.c_str())) {
      *format = fmt;
      return io;
    }
  }
  return nullptr;
}

std::string DictString(const itk::MetaDataDictionary& dict, const std::string& key) {
  std::string value;
  itk::ExposeMetaData<std::string>(dict, key, value);
  return value;
}

// Metres per unit for a spatial unit name, or 0 when unknown.
double MetresPerUnit(const std::string& unit) {
  const std::string u = Lower(unit);
  if (u == "mm" || u == "millimeter" || u == "millimetre") return 1e-3;
  if (u == "m" || u == "meter" || u == "metre") return 1.0;
  if (u == "cm") return 1e-2;
  if (u == "um" || u == "micron" || u == "\xC2\xB5m") return 1e-6;
  return 0.0;
}

// NRRD `space units` (ITK's NrrdImageIO drops the field). Scans only the header's field lines
// for that one field; ITK reads everything else. Returns metres per unit of ITK's numbers.
double NrrdMetresPerUnit(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (int n = 0; n < 4096 && std::getline(in, line) && !line.empty() && line != "\r"; ++n) {
    if (line.rfind("space units:", 0) != 0) continue;
    std::set<std::string> units;
    // Every "quoted" token of the line.
    for (std::size_t open = line.find('"'); open != std::string::npos;) {
      const std::size_t close = line.find('"', open + 1);
      if (close == std::string::npos) break;
      units.insert(line.substr(open + 1, close - open - 1));
      open = line.find('"', close + 1);
    }
    if (units.size() != 1) Fail(path, "NRRD 'space units' must name one unit for every axis: '" + line + "'");
    const double m = MetresPerUnit(*units.begin());
    if (m == 0.0) Fail(path, "NRRD 'space units' \"" + *units.begin() + "\" is not a length unit (m, cm, mm, um)");
    return m;
  }
  return 1e-3;  // NRRD convention for medical volumes: mm
}

// Metres per unit of the origin ITK reports for a NIfTI file. ITK 5.2 converts pixdim to mm by
// xyzt_units but leaves qoffset/srow (the origin) in the file's unit.
double NiftiOriginMetresPerUnit(const itk::MetaDataDictionary& dict) {
  const std::string units = DictString(dict, "xyzt_units");
  const int code = units.empty() ? 0 : (std::stoi(units) & 0x07);
  switch (code) {
    case 1:
      return 1.0;  // NIFTI_UNITS_METER
    case 3:
      return 1e-6;  // NIFTI_UNITS_MICRON
    default:
      return 1e-3;  // NIFTI_UNITS_MM or unknown: mm
  }
}

// "(i, j, k)" of storage index v (x fastest).
std::string VoxelAt(std::size_t v, const haptics::Index3& dims) {
  const auto nx = static_cast<std::size_t>(dims.x()), ny = static_cast<std::size_t>(dims.y());
  return fmt::format("({}, {}, {})", v % nx, v / nx % ny, v / nx / ny);
}

constexpr const char* kIntensityHint = "this looks like an intensity image (CT/MRI), not a label map";

template <typename T>
void ConvertLabels(const std::vector<char>& buffer, std::vector<Label>& out, const haptics::Index3& dims,
                   const std::filesystem::path& path, int layers) {
  const T* src = reinterpret_cast<const T*>(buffer.data());
  for (std::size_t v = 0; v < out.size(); ++v) {
    const T value = src[v];
    if constexpr (std::is_floating_point_v<T>) {
      // Floating-point voxels are refused: what they hold says why.
      if (!std::isfinite(value) || value != std::floor(value)) {
        std::ostringstream text;
        text << value;
        Fail(path, "float voxels with non-integer values (" + text.str() + " at voxel " +
                       VoxelAt(v / static_cast<std::size_t>(layers), dims) + "); " + kIntensityHint);
      }
      if (value < 0) {
        Fail(path, "float voxels with negative values (" + std::to_string(static_cast<long long>(value)) +
                       " at voxel " + VoxelAt(v / static_cast<std::size_t>(layers), dims) + "); " + kIntensityHint);
      }
      if (v + 1 == out.size()) {
        Fail(path, "pixel type '" + std::string(std::is_same_v<T, float> ? "float" : "double") +
                       "' holds whole numbers only, but labels must be integers: save the label map "
                       "as uint8, uint16 or int32");
      }
    } else {
      if constexpr (std::is_signed_v<T>) {
        if (value < 0) {
          Fail(path, "voxel " + VoxelAt(v / static_cast<std::size_t>(layers), dims) + " holds " +
                         std::to_string(value) +
                         ": labels are 0 (background) or positive, and negative values are what a CT holds "
                         "(Hounsfield units): " +
                         kIntensityHint);
        }
      }
      if constexpr (std::cmp_greater(std::numeric_limits<T>::max(), std::numeric_limits<Label>::max())) {
        if (std::cmp_greater(value, std::numeric_limits<Label>::max())) {
          Fail(path, "label value " + std::to_string(value) + " at voxel " +
                         VoxelAt(v / static_cast<std::size_t>(layers), dims) + " does not fit in int32");
        }
      }
    }
    out[v] = static_cast<Label>(value);
  }
}

// `layers` > 1: `buffer` holds that many values per voxel (a layered segmentation, interleaved).
void ConvertBuffer(itk::IOComponentEnum type, const std::vector<char>& buffer, std::vector<Label>& out,
                   const haptics::Index3& dims, const std::filesystem::path& path, int layers = 1) {
  using C = itk::IOComponentEnum;
  switch (type) {
    case C::UCHAR:
      return ConvertLabels<unsigned char>(buffer, out, dims, path, layers);
    case C::CHAR:
      return ConvertLabels<signed char>(buffer, out, dims, path, layers);
    case C::USHORT:
      return ConvertLabels<unsigned short>(buffer, out, dims, path, layers);
    case C::SHORT:
      return ConvertLabels<short>(buffer, out, dims, path, layers);
    case C::UINT:
      return ConvertLabels<unsigned int>(buffer, out, dims, path, layers);
    case C::INT:
      return ConvertLabels<int>(buffer, out, dims, path, layers);
    case C::ULONG:
      return ConvertLabels<unsigned long>(buffer, out, dims, path, layers);
    case C::LONG:
      return ConvertLabels<long>(buffer, out, dims, path, layers);
    case C::ULONGLONG:
      return ConvertLabels<unsigned long long>(buffer, out, dims, path, layers);
    case C::LONGLONG:
      return ConvertLabels<long long>(buffer, out, dims, path, layers);
    case C::FLOAT:
      return ConvertLabels<float>(buffer, out, dims, path, layers);
    case C::DOUBLE:
      return ConvertLabels<double>(buffer, out, dims, path, layers);
    default:
      Fail(path, "pixel type '" + itk::ImageIOBase::GetComponentTypeAsString(type) +
                     "' is not an integer type: labels must be integers");
  }
}

// A NIfTI-2 file through nifticlib (ITK 5.2 does not read NIfTI-2), as the ITK path would give it
// for NIfTI-1: the same component type names, label conversion and geometry checks.
LoadedVolume LoadNifti2(const std::filesystem::path& path) {
  Nifti2Volume file = ReadNifti2Volume(path);
  using C = itk::IOComponentEnum;
  using N = Nifti2Volume::Component;
  // The component types ITK 5.2 reports for these NIfTI-1 datatypes (64-bit ones as long).
  C component = C::UCHAR;
  switch (file.component) {
    case N::kInt8:
      component = C::CHAR;
      break;
    case N::kUInt8:
      component = C::UCHAR;
      break;
    case N::kInt16:
      component = C::SHORT;
      break;
    case N::kUInt16:
      component = C::USHORT;
      break;
    case N::kInt32:
      component = C::INT;
      break;
    case N::kUInt32:
      component = C::UINT;
      break;
    case N::kInt64:
      component = C::LONG;
      break;
    case N::kUInt64:
      component = C::ULONG;
      break;
  }
  std::optional<haptics::LabelVolume> volume;
  try {
    volume.emplace(file.dims, file.origin_m, file.spacing_m, file.direction);
  } catch (const std::invalid_argument& e) {
    Fail(path, std::string("invalid geometry: ") + e.what());
  }
  ConvertBuffer(component, file.voxels, volume->mutable_labels(), file.dims, path);
  return LoadedVolume{std::move(*volume), {}, "nifti", itk::ImageIOBase::GetComponentTypeAsString(component), {}};
}

// One 3D Slicer segment as its header keys give it (SegmentN_Name/_Color/_LabelValue/_Layer).
struct Segment {
  int index = 0;  // N of SegmentN_
  int layer = 0;  // SegmentN_Layer (0 when the key is absent)
  bool layer_given = false;
  Label value = 0;          // SegmentN_LabelValue: its voxels' value in its layer
  haptics::LabelInfo info;  // id not yet assigned
};

std::vector<Segment> ReadSegments(const itk::MetaDataDictionary& dict, const std::filesystem::path& path) {
  // Keys "Segment<digits>_...".
  std::set<int> indices;
  for (const std::string& key : dict.GetKeys()) {
    if (key.rfind("Segment", 0) != 0) continue;
    std::size_t end = 7;
    while (end < key.size() && std::isdigit(static_cast<unsigned char>(key[end]))) ++end;
    if (end > 7 && end < key.size() && key[end] == '_' && end - 7 < 9)
      indices.insert(std::stoi(key.substr(7, end - 7)));
  }
  const auto parse_int = [&](const std::string& key, const std::string& text, long long lo, long long hi,
                             const char* what) {
    std::size_t used = 0;
    try {
      const long long value = std::stoll(text, &used);
      if (used != text.size() || value < lo || value > hi) throw std::out_of_range("");
      return value;
    } catch (const std::exception&) {
      Fail(path, key + " '" + text + "' is not " + what);
    }
  };
  std::vector<Segment> segments;
  for (const int s : indices) {
    const std::string prefix = "Segment" + std::to_string(s) + "_";
    Segment segment;
    segment.index = s;
    const std::string value_text = DictString(dict, prefix + "LabelValue");
    if (value_text.empty()) Fail(path, "segment " + std::to_string(s) + " has no " + prefix + "LabelValue");
    segment.value = static_cast<Label>(
        parse_int(prefix + "LabelValue", value_text, 1, std::numeric_limits<Label>::max(), "a positive int32 label"));
    const std::string layer_text = DictString(dict, prefix + "Layer");
    if (!layer_text.empty()) {
      segment.layer = static_cast<int>(parse_int(prefix + "Layer", layer_text, 0, 1 << 20, "a layer index ≥ 0"));
      segment.layer_given = true;
    }
    // Leading and trailing blanks trimmed: a scenario's YAML names have none.
    std::string name = DictString(dict, prefix + "Name");
    name.erase(0, name.find_first_not_of(" \t\r"));
    name.erase(name.find_last_not_of(" \t\r") + 1);
    segment.info.name = name.empty() ? "segment_" + std::to_string(s) : name;
    const std::string colour = DictString(dict, prefix + "Color");
    if (!colour.empty()) {
      std::istringstream in(colour);
      for (auto& c : segment.info.rgb) {
        double f = -1.0;
        if (!(in >> f) || !(f >= 0.0 && f <= 1.0))
          Fail(path, prefix + "Color '" + colour + "' is not three floats in 0..1");
        c = static_cast<std::uint8_t>(std::lround(f * 255.0));
      }
    }
    segments.push_back(std::move(segment));
  }
  return segments;
}

// The segments of a file of `layer_count` layers → the label table, and per layer the map from a
// voxel value to its label id. One layer: a segment's id is its LabelValue. Several: segments are
// taken by layer, then by N; each keeps its LabelValue unless an earlier one has it, and then
// takes the next id above the file's largest LabelValue (docs/scenarios.md, "Label volumes").
haptics::LabelTable SegmentTable(std::vector<Segment> segments, int layer_count,
                                 std::vector<std::map<Label, Label>>* id_of_value, const std::filesystem::path& path) {
  std::stable_sort(segments.begin(), segments.end(),
                   [](const Segment& a, const Segment& b) { return a.layer < b.layer; });
  id_of_value->assign(static_cast<std::size_t>(layer_count), {});
  Label largest = 0;
  for (const Segment& s : segments) largest = std::max(largest, s.value);
  std::set<Label> used;
  std::map<std::pair<int, Label>, int> first_with;  // (layer, value) → segment N
  long long next_free = static_cast<long long>(largest) + 1;
  haptics::LabelTable table;
  for (Segment& s : segments) {
    const std::string prefix = "Segment" + std::to_string(s.index) + "_";
    if (s.layer >= layer_count) {
      Fail(path, prefix + "Layer is " + std::to_string(s.layer) + " but the file has " + std::to_string(layer_count) +
                     " layer(s) (layers 0.." + std::to_string(layer_count - 1) + ")");
    }
    if (layer_count > 1 && !s.layer_given)
      Fail(path, "segment " + std::to_string(s.index) + " has no " + prefix + "Layer");
    const auto [it, fresh] = first_with.emplace(std::make_pair(s.layer, s.value), s.index);
    if (!fresh) {
      Fail(path, "segments " + std::to_string(it->second) + " and " + std::to_string(s.index) +
                     " both have LabelValue " + std::to_string(s.value) + " in layer " + std::to_string(s.layer));
    }
    Label id = s.value;
    if (layer_count > 1 && used.count(id)) {
      if (next_free > std::numeric_limits<Label>::max()) Fail(path, "too many segments for int32 label ids");
      id = static_cast<Label>(next_free++);
    }
    used.insert(id);
    (*id_of_value)[static_cast<std::size_t>(s.layer)][s.value] = id;
    s.info.id = id;
    try {
      table.Add(s.info);
    } catch (const std::invalid_argument& e) {
      Fail(path, std::string("bad segment table: ") + e.what());
    }
  }
  return table;
}

// Splits interleaved layer values (layer fastest, as Slicer's list axis is the first) into layer
// 0 (`first`) and the upper layers, each value replaced by its segment's label id. A non-zero value
// no segment of its layer declares is refused.
void SplitLayers(const std::vector<Label>& interleaved, const std::vector<std::map<Label, Label>>& id_of_value,
                 const haptics::Index3& dims, std::vector<Label>& first, std::vector<std::vector<Label>>& upper,
                 const std::filesystem::path& path) {
  const std::size_t layers = id_of_value.size();
  const std::size_t voxels = first.size();
  upper.assign(layers - 1, std::vector<Label>(voxels, 0));
  for (std::size_t l = 0; l < layers; ++l) {
    std::vector<Label>& out = l == 0 ? first : upper[l - 1];
    const std::map<Label, Label>& ids = id_of_value[l];
    // Most voxels repeat their neighbour's value: look the map up only when it changes.
    Label last_value = 0, last_id = 0;
    for (std::size_t v = 0; v < voxels; ++v) {
      const Label value = interleaved[v * layers + l];
      if (value == 0) {
        out[v] = 0;
        continue;
      }
      if (value != last_value) {
        const auto it = ids.find(value);
        if (it == ids.end()) {
          const std::size_t nx = static_cast<std::size_t>(dims.x()), ny = static_cast<std::size_t>(dims.y());
          std::string declared;
          for (const auto& [val, id] : ids) declared += (declared.empty() ? "" : ", ") + std::to_string(val);
          Fail(path, "voxel (" + std::to_string(v % nx) + ", " + std::to_string(v / nx % ny) + ", " +
                         std::to_string(v / (nx * ny)) + ") of layer " + std::to_string(l) + " holds value " +
                         std::to_string(value) + ", which no segment of that layer declares (its LabelValues: " +
                         (declared.empty() ? "none" : declared) + ")");
        }
        last_value = value;
        last_id = it->second;
      }
      out[v] = last_id;
    }
  }
}

// ITK 5.2's MetaIO reads as many numbers as a header's NDims says, and with a corrupt NDims (say
// 99999999999999999999) it does not return: check that value before ITK reads the header.
void CheckMetaImageDimensions(const std::filesystem::path& path) {
  constexpr std::size_t kMaxHeaderBytes = 64 * 1024;
  constexpr long kMaxDims = 16;
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t read = 0;
  while (read < kMaxHeaderBytes && std::getline(in, line)) {
    read += line.size() + 1;
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    std::string key = line.substr(0, eq);
    key.erase(key.find_last_not_of(" \t") + 1);
    if (key == "ElementDataFile") return;  // the header ends here
    if (key != "NDims") continue;
    std::istringstream value(line.substr(eq + 1));
    long n = 0;
    std::string rest;
    if (!(value >> n) || (value >> rest) || n < 1 || n > kMaxDims) {
      Fail(path,
           "MetaImage NDims '" + line.substr(eq + 1) + "' is not a dimension count in 1.." + std::to_string(kMaxDims));
    }
  }
}

}  // namespace

LoadedVolume LoadLabelVolume(const std::filesystem::path& path) {
  if (const auto problem = InputFileProblem(path)) Fail(path, *problem);
  std::error_code ec;
  if (std::filesystem::file_size(path, ec) == 0) Fail(path, "file is empty");
  // NIfTI-2 by content (sizeof_hdr 540), whatever the name says: nifticlib, not ITK.
  if (IsNifti2File(path)) return LoadNifti2(path);

  std::string format;
  itk::ImageIOBase::Pointer io = FindReader(path, &format);
  if (!io) {
    Fail(path, "not a volume that ITK can read (supported: .nrrd, .nhdr, .seg.nrrd, .nii, .nii.gz, .mha, .mhd)");
  }
  io->SetFileName(path.string());
  if (format == "metaimage") CheckMetaImageDimensions(path);
  try {
    io->ReadImageInformation();
  } catch (const itk::ExceptionObject& e) {
    Fail(path, std::string("cannot read the header: ") + ItkReason(e));
  }
  const itk::MetaDataDictionary& dict = io->GetMetaDataDictionary();
  const std::vector<Segment> segments = ReadSegments(dict, path);
  const unsigned dim = io->GetNumberOfDimensions();
  // A layered Slicer segmentation (4D, the first axis of kind "list" holding the layers): ITK
  // reports it as 3D with one component per layer.
  const unsigned components = io->GetNumberOfComponents();
  const bool layered = !segments.empty() && format == "nrrd" && io->GetPixelType() == itk::IOPixelEnum::VECTOR;
  if (dim != 3) Fail(path, "image has " + std::to_string(dim) + " dimensions; a label volume must be 3D");
  if (!layered && (components != 1 || io->GetPixelType() != itk::IOPixelEnum::SCALAR)) {
    Fail(path, "pixels have " + std::to_string(components) + " component(s) of kind '" +
                   itk::ImageIOBase::GetPixelTypeAsString(io->GetPixelType()) +
                   "'; labels must be integers, one per voxel");
  }
  const int layer_count = layered ? static_cast<int>(components) : 1;
  std::vector<std::map<Label, Label>> id_of_value;
  const haptics::LabelTable labels = SegmentTable(segments, layer_count, &id_of_value, path);
  const itk::IOComponentEnum component = io->GetComponentType();
  const std::string pixel_type = itk::ImageIOBase::GetComponentTypeAsString(component);
  if (component == itk::IOComponentEnum::LDOUBLE) {
    Fail(path, "pixel type '" + pixel_type + "' is floating point: labels must be integers");
  }

  // Geometry: ITK's numbers in the file's unit (mm unless the file says otherwise), LPS.
  double spacing_m_per_unit = 1e-3;
  double origin_m_per_unit = 1e-3;
  if (format == "nrrd") {
    spacing_m_per_unit = origin_m_per_unit = NrrdMetresPerUnit(path);
  } else if (format == "nifti") {
    origin_m_per_unit = NiftiOriginMetresPerUnit(dict);  // spacing already converted to mm by ITK
  }
  haptics::Index3 dims;
  haptics::Vec3 origin, spacing;
  haptics::Mat3 direction;
  for (unsigned a = 0; a < 3; ++a) {
    const itk::SizeValueType n = io->GetDimensions(a);
    if (n < 1 || n > static_cast<itk::SizeValueType>(std::numeric_limits<int>::max())) {
      Fail(path, "axis " + std::to_string(a) + " has " + std::to_string(n) + " voxels");
    }
    dims[a] = static_cast<int>(n);
    origin[a] = io->GetOrigin(a) * origin_m_per_unit;
    spacing[a] = io->GetSpacing(a) * spacing_m_per_unit;
    const std::vector<double> column = io->GetDirection(a);
    for (unsigned r = 0; r < 3; ++r) direction(r, a) = column.at(r);
  }
  const std::size_t voxels = static_cast<std::size_t>(dims.x()) * dims.y() * dims.z();
  if (voxels > (std::size_t{1} << 31)) Fail(path, "volume has " + std::to_string(voxels) + " voxels (limit 2^31)");
  const std::size_t values = voxels * static_cast<std::size_t>(layer_count);
  if (values > (std::size_t{1} << 31)) {
    Fail(path, "segmentation has " + std::to_string(layer_count) + " layers of " + std::to_string(voxels) +
                   " voxels (limit 2^31 values)");
  }
  // The header's size, before a voxel is read: a 1 KB header may claim gigabytes.
  if (const auto over = OverMemoryBudget(
          LabelVolumeBytes(static_cast<double>(values), static_cast<double>(io->GetComponentSize())),
          fmt::format("the volume's {} x {} x {} voxels{} of {} ({} bytes each, its header)", dims.x(), dims.y(),
                      dims.z(), layer_count > 1 ? fmt::format(" in {} layers", layer_count) : std::string(), pixel_type,
                      io->GetComponentSize()))) {
    Fail(path, *over);
  }

  std::vector<char> buffer;
  try {
    itk::ImageIORegion region(3);
    for (unsigned a = 0; a < 3; ++a) {
      region.SetIndex(a, 0);
      region.SetSize(a, io->GetDimensions(a));
    }
    io->SetIORegion(region);
    buffer.resize(static_cast<std::size_t>(io->GetImageSizeInBytes()));
    if (buffer.size() != values * io->GetComponentSize()) Fail(path, "inconsistent image size");
    io->Read(buffer.data());
  } catch (const itk::ExceptionObject& e) {
    Fail(path, std::string("cannot read the voxel data (truncated or corrupt?): ") + ItkReason(e));
  }

  std::optional<haptics::LabelVolume> volume;
  try {
    volume.emplace(dims, origin, spacing, direction);
  } catch (const std::invalid_argument& e) {
    Fail(path, std::string("invalid geometry: ") + e.what());
  }
  LoadedVolume loaded{std::move(*volume), labels, format, pixel_type, {}};
  if (layer_count == 1) {
    ConvertBuffer(component, buffer, loaded.volume.mutable_labels(), dims, path);
  } else {
    std::vector<Label> interleaved(values);
    ConvertBuffer(component, buffer, interleaved, dims, path, layer_count);
    buffer = {};
    SplitLayers(interleaved, id_of_value, dims, loaded.volume.mutable_labels(), loaded.upper_layers, path);
  }
  return loaded;
}

void CheckLabelMap(const LoadedVolume& v, const std::filesystem::path& path) {
  std::set<Label> unnamed;
  Label last = 0;  // voxels come in runs of one label: look each run up once
  for (const Label label : v.volume.labels()) {
    if (label == last) continue;
    last = label;
    if (v.labels.Find(label) != nullptr || unnamed.count(label) != 0) continue;
    unnamed.insert(label);
    if (static_cast<int>(unnamed.size()) > kMaxUnnamedLabels) {
      Fail(path, fmt::format("the volume holds more than {} distinct label values that its label table does not "
                             "name (values {} … {} among them); a segmentation has at most a few hundred, an image "
                             "thousands: {}; to use it anyway, name its labels in world.anatomy.volume.label_table",
                             kMaxUnnamedLabels, *unnamed.begin(), *unnamed.rbegin(), kIntensityHint));
    }
  }
}

}  // namespace hapnav::sim
