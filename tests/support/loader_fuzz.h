#pragma once
// Seeded mutation fuzzing of the file loaders (docs/design.md §10: bad input gets a clear message naming
// the file, never a crash, a hang or an unnamed error). Each mutation of a valid file is written
// to a path and handed to a loader, which must load it or throw a std::exception naming the file.
// Under the asan preset the same runs also check memory safety.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

namespace hapnav::test {

/// One random edit of `bytes`, at a position among its first `span` bytes: overwrite 1–8 bytes,
/// truncate, delete a chunk, repeat a chunk, or write a number that is huge, negative, NaN or not
/// a number over a stretch (text formats parse those). Deterministic for a given generator state.
inline std::string Mutate(std::string bytes, std::mt19937& rng, std::size_t span = std::string::npos) {
  if (bytes.empty()) return bytes;
  auto at = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  const std::size_t size = std::min(span, bytes.size());
  switch (at(6)) {
    case 0: {
      const std::size_t count = 1 + at(8);
      for (std::size_t i = 0; i < count; ++i) bytes[at(size)] = static_cast<char>(at(256));
      break;
    }
    case 1:
      bytes.resize(at(size));
      break;
    case 2: {
      const std::size_t from = at(size);
      bytes.erase(from, 1 + at(std::min<std::size_t>(64, size - from)));
      break;
    }
    case 3: {
      const std::size_t from = at(size);
      bytes.insert(from, bytes.substr(from, 1 + at(std::min<std::size_t>(64, size - from))));
      break;
    }
    default: {
      static const char* const kNumbers[] = {
          "99999999999999999999", "-1", "nan", "1e308", "-0", "inf", "x", "4294967297"};
      const std::string number = kNumbers[at(8)];
      const std::size_t from = at(size);
      bytes.replace(from, std::min(number.size(), size - from), number);
      break;
    }
  }
  return bytes;
}

inline void WriteFile(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Writes `iterations` mutations of `valid` to `path` (seeded by `seed`) and calls load(path) on
/// each. A mutation must load, or throw a std::exception whose message names the file (its file
/// name at least). Returns how many mutations loaded, so a caller can see both outcomes occur.
/// `span` limits the edits to the file's first bytes (see Mutate).
template <typename Load>
int FuzzLoader(const std::string& valid, const std::filesystem::path& path, int iterations, unsigned seed, Load load,
               std::size_t span = std::string::npos) {
  std::mt19937 rng(seed);
  int loaded = 0;
  for (int i = 0; i < iterations; ++i) {
    WriteFile(path, Mutate(valid, rng, span));
    try {
      load(path);
      ++loaded;
    } catch (const std::exception& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path.filename().string()), std::string::npos)
          << "mutation " << i << " of " << path.filename() << ": the error does not name the file: " << what;
    } catch (...) {
      ADD_FAILURE() << "mutation " << i << " of " << path.filename() << " threw something that is not a std::exception";
    }
  }
  return loaded;
}

}  // namespace hapnav::test
