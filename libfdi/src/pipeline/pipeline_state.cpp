#include "fdi/pipeline/pipeline_state.hpp"

// The one translation unit that includes cereal: libfdi's headers list their state in
// `template <class Archive> void SerializeState(Archive&)` members, instantiated here with the
// portable binary archives. The archive functions below replace cereal's std::vector,
// std::string and std::optional support (not included): a restore loads into a pipeline built
// from the same options, so every length is checked against the one the constructor gave
// instead of being taken from the bytes, and the lengths that are state (fdi::state::Resizable,
// strings) grow with what is actually read, so that a malformed length cannot allocate more
// than the bytes hold.
#include <algorithm>
#include <cereal/archives/portable_binary.hpp>
#include <cereal/types/array.hpp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <istream>
#include <optional>
#include <ostream>
#include <streambuf>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "fdi/common/error.hpp"
#include "fdi/common/state_archive.hpp"
#include "fdi/scenario/fdi_params.hpp"

namespace fdi::internal {
namespace {

[[noreturn]] void MalformedState(const std::string& what) {
  throw InvalidArgument("pipeline state is malformed: " + what);
}

}  // namespace
}  // namespace fdi::internal

namespace cereal {

// A class with a SerializeState member lists its own state.
template <class Archive, class T>
auto CEREAL_SERIALIZE_FUNCTION_NAME(Archive& ar, T& t) -> decltype(t.SerializeState(ar)) {
  t.SerializeState(ar);
}

// A bool is one byte, 0 or 1: any other value is refused rather than loaded into a bool.
inline void CEREAL_LOAD_FUNCTION_NAME(PortableBinaryInputArchive& ar, bool& b) {
  std::uint8_t byte = 0;
  ar.loadBinary<1>(&byte, 1);
  if (byte > 1) fdi::internal::MalformedState("a flag of value " + std::to_string(byte));
  b = byte != 0;
}

// std::vector: its length, then its elements. Loaded into a vector of the same length only.
template <class Archive, class T, class A>
void CEREAL_SAVE_FUNCTION_NAME(Archive& ar, const std::vector<T, A>& v) {
  ar(static_cast<std::uint64_t>(v.size()));
  if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    ar(binary_data(v.data(), v.size() * sizeof(T)));
  } else {
    for (const auto& x : v) ar(x);
  }
}
template <class Archive, class T, class A>
void CEREAL_LOAD_FUNCTION_NAME(Archive& ar, std::vector<T, A>& v) {
  std::uint64_t size = 0;
  ar(size);
  if (size != v.size()) {
    fdi::internal::MalformedState("a list of " + std::to_string(size) +
                                  " entries where this pipeline has " + std::to_string(v.size()));
  }
  if constexpr (std::is_same_v<T, bool>) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      bool b = false;
      ar(b);
      v[i] = b;
    }
  } else if constexpr (std::is_arithmetic_v<T>) {
    ar(binary_data(v.data(), v.size() * sizeof(T)));
  } else {
    for (auto& x : v) ar(x);
  }
}

// A container whose length is state: its length, then its elements, appended one by one.
template <class Archive, class C>
void CEREAL_SAVE_FUNCTION_NAME(Archive& ar, const fdi::state::Resizable<C>& r) {
  const C& c = r.container;  // const: std::vector<bool> then gives bools
  ar(static_cast<std::uint64_t>(c.size()));
  for (const auto& x : c) ar(x);
}
template <class Archive, class C>
void CEREAL_LOAD_FUNCTION_NAME(Archive& ar, fdi::state::Resizable<C>& r) {
  std::uint64_t size = 0;
  ar(size);
  r.container.clear();
  for (std::uint64_t i = 0; i < size; ++i) {
    typename C::value_type x{};
    ar(x);
    r.container.push_back(std::move(x));
  }
}

// An integer that indexes or counts: refused outside its range.
template <class Archive, class Int>
void CEREAL_SAVE_FUNCTION_NAME(Archive& ar, const fdi::state::Bounded<Int>& b) {
  ar(b.value);
}
template <class Archive, class Int>
void CEREAL_LOAD_FUNCTION_NAME(Archive& ar, fdi::state::Bounded<Int>& b) {
  Int v{};
  ar(v);
  bool inside = false;
  if constexpr (std::is_signed_v<Int>) {
    inside = static_cast<long long>(v) >= b.min && static_cast<long long>(v) <= b.max;
  } else {
    const auto u = static_cast<unsigned long long>(v);
    inside = (b.min <= 0 || u >= static_cast<unsigned long long>(b.min)) && b.max >= 0 &&
             u <= static_cast<unsigned long long>(b.max);
  }
  if (!inside) {
    fdi::internal::MalformedState(std::string(b.what) + " " + std::to_string(v) + " outside [" +
                                  std::to_string(b.min) + ", " + std::to_string(b.max) + "]");
  }
  b.value = v;
}

// std::string: its length, then its bytes, read in chunks.
template <class Archive>
void CEREAL_SAVE_FUNCTION_NAME(Archive& ar, const std::string& s) {
  ar(static_cast<std::uint64_t>(s.size()));
  ar(binary_data(s.data(), s.size()));
}
template <class Archive>
void CEREAL_LOAD_FUNCTION_NAME(Archive& ar, std::string& s) {
  std::uint64_t size = 0;
  ar(size);
  s.clear();
  while (s.size() < size) {
    const std::size_t start = s.size();
    const auto chunk = static_cast<std::size_t>(std::min<std::uint64_t>(4096, size - start));
    s.resize(start + chunk);
    ar(binary_data(&s[start], chunk));
  }
}

// std::optional: engaged or not, then the value. Whether it is engaged comes from the options
// (a feasible channel has an evaluator): loaded into one engaged alike only.
template <class Archive, class T>
void CEREAL_SAVE_FUNCTION_NAME(Archive& ar, const std::optional<T>& o) {
  ar(o.has_value());
  if (o) ar(*o);
}
template <class Archive, class T>
void CEREAL_LOAD_FUNCTION_NAME(Archive& ar, std::optional<T>& o) {
  bool engaged = false;
  ar(engaged);
  if (engaged != o.has_value()) {
    fdi::internal::MalformedState(engaged ? "a value where this pipeline has none"
                                          : "no value where this pipeline has one");
  }
  if (o) ar(*o);
}

// Eigen::Matrix (dynamic or fixed size): rows, cols, then the coefficients in storage order.
// Loaded into a matrix of the same shape only.
template <class Archive, class S, int R, int C, int O, int MR, int MC>
void CEREAL_SAVE_FUNCTION_NAME(Archive& ar, const Eigen::Matrix<S, R, C, O, MR, MC>& m) {
  ar(static_cast<std::int64_t>(m.rows()), static_cast<std::int64_t>(m.cols()));
  ar(binary_data(m.data(), static_cast<std::size_t>(m.size()) * sizeof(S)));
}
template <class Archive, class S, int R, int C, int O, int MR, int MC>
void CEREAL_LOAD_FUNCTION_NAME(Archive& ar, Eigen::Matrix<S, R, C, O, MR, MC>& m) {
  std::int64_t rows = 0, cols = 0;
  ar(rows, cols);
  if (rows != m.rows() || cols != m.cols()) {
    fdi::internal::MalformedState("a " + std::to_string(rows) + "×" + std::to_string(cols) +
                                  " matrix where this pipeline has " + std::to_string(m.rows()) +
                                  "×" + std::to_string(m.cols()));
  }
  ar(binary_data(m.data(), static_cast<std::size_t>(m.size()) * sizeof(S)));
}

}  // namespace cereal

namespace fdi::pipeline {
namespace {

// The header: the magic, the format version (4 bytes), the archive's length and its checksum
// (8 bytes each), all little-endian.
constexpr char kMagic[8] = {'F', 'D', 'I', 'P', 'S', 'T', 'A', 'T'};
constexpr std::size_t kVersionAt = 8, kLengthAt = 12, kChecksumAt = 20, kHeaderBytes = 28;
// A differing fingerprint value is shown up to this many characters.
constexpr std::size_t kShownValueChars = 80;

void PutLittleEndian(std::uint64_t value, int bytes, char* out) {
  for (int k = 0; k < bytes; ++k) out[k] = static_cast<char>((value >> (8 * k)) & 0xffu);
}

std::uint64_t GetLittleEndian(const char* in, int bytes) {
  std::uint64_t value = 0;
  for (int k = 0; k < bytes; ++k) {
    value |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[k])) << (8 * k);
  }
  return value;
}

/// 64-bit FNV-1a over the archive's 8-byte little-endian words (the last one zero-padded): each
/// step h ← (h ⊕ w)·p is a bijection of h, so any one changed word changes the checksum. It
/// guards against corruption on the way, not against forgery.
std::uint64_t Checksum(const char* data, std::size_t size) {
  constexpr std::uint64_t kPrime = 0x100000001b3ull;
  std::uint64_t h = 0xcbf29ce484222325ull;
  std::size_t k = 0;
  for (; k + 8 <= size; k += 8) h = (h ^ GetLittleEndian(data + k, 8)) * kPrime;
  if (k < size) h = (h ^ GetLittleEndian(data + k, static_cast<int>(size - k))) * kPrime;
  return h;
}

std::string Hex(std::uint64_t x) {
  char buffer[20];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(x));
  return buffer;
}

/// Appends what is written to a string (no copy at the end).
class StringSink : public std::streambuf {
 public:
  explicit StringSink(std::string* out) : out_(out) {}

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    out_->append(s, static_cast<std::size_t>(n));
    return n;
  }
  int_type overflow(int_type c) override {
    if (!traits_type::eq_int_type(c, traits_type::eof()))
      out_->push_back(traits_type::to_char_type(c));
    return traits_type::not_eof(c);
  }

 private:
  std::string* out_;
};

/// Reads bytes held elsewhere (no copy).
class MemorySource : public std::streambuf {
 public:
  MemorySource(const char* data, std::size_t size) {
    char* begin = const_cast<char*>(data);  // read only: the get area is never written
    setg(begin, begin, begin + size);
  }
};

/// One entry of the fingerprint: an option the pipeline reads, or something the constructor
/// derives from the options, by name, with its value as text (doubles to 17 digits: exact).
struct Field {
  std::string name, value;
};
using Fingerprint = std::vector<Field>;

std::string Text(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}
std::string Text(int x) { return std::to_string(x); }
template <class Range>
std::string List(const Range& values) {
  std::string out;
  for (const auto& v : values) out += (out.empty() ? "" : ", ") + Text(v);
  return out;
}

Fingerprint FingerprintOf(const FdiPipeline& p) {
  const PipelineOptions& o = p.options();
  Fingerprint f;
  auto add = [&f](std::string name, std::string value) {
    f.push_back({std::move(name), std::move(value)});
  };
  // What the constructor derives: the platoon's size and the bank's channels.
  add("vehicles", Text(p.vehicles()));
  add("channels", Text(static_cast<int>(p.design().channels.size())));
  add("channel vehicles", List(p.channel_vehicle()));
  std::vector<int> quotients;
  for (const auto& ch : p.design().channels) quotients.push_back(ch.quotient_dimension());
  add("channel quotient dimensions", List(quotients));
  // The options it is derived from, and the ones a step reads.
  add("period_s", Text(o.period_s));
  add("detector", std::string(decision::ToString(o.detector)));
  add("threshold_scale", Text(o.threshold_scale));
  const model::PlatoonParams& pl = o.platoon;
  add("platoon.length_m", List(pl.length_m));
  add("platoon.gains", List(pl.gains));
  add("platoon.engine_tau_s", List(pl.engine_tau_s));
  add("platoon.headway_s", Text(pl.headway_s));
  add("platoon.min_gap_m", Text(pl.min_gap_m));
  add("platoon.cruise_speed_m_s", Text(pl.cruise_speed_m_s));
  add("platoon.wheel_radius_m", Text(pl.wheel_radius_m));
  add("platoon.wheelbase_m", Text(pl.wheelbase_m));
  add("platoon.origin.lat_deg", Text(pl.origin.lat_deg));
  add("platoon.origin.lon_deg", Text(pl.origin.lon_deg));
  // The detector and component thresholds, filters and windows (DESIGN §7).
  for (const scenario::FdiKey& key : scenario::kFdiKeys) {
    const std::string name = std::string(key.section) + "." + key.name;
    add(name, key.field ? Text(o.fdi.*key.field) : Text(o.fdi.confirm_samples));
  }
  add("gps_rate_hz", Text(o.gps_rate_hz));
  add("input_hold_s", Text(o.input_hold_s));
  add("component_confirm_s", Text(o.component_confirm_s));
  add("component_clear_fraction", Text(o.component_clear_fraction));
  add("component_settle_s", Text(o.component_settle_s));
  add("data_fault_s", Text(o.data_fault_s));
  add("noise_estimation_start_s", Text(o.noise_estimation_start_s));
  add("exclusion_margin", Text(o.exclusion_margin));
  for (int r = 0; r < residual::kComponentResidualCount; ++r) {
    const std::string name = "sequential." + std::string(residual::ComponentResidualName(r));
    const decision::BlockCusumOptions& s = o.sequential[r];
    add(name, List(std::vector<double>{s.block_s, s.reference, s.threshold, s.cap}));
  }
  add("sequential_sigma", List(o.sequential_sigma));
  const decision::EvidenceNoise& e = o.evidence_noise;
  add("evidence_noise.block_s", Text(e.block_s));
  add("evidence_noise.increment_blocks", Text(e.increment_blocks));
  add("evidence_noise.sigma", List(e.sigma));
  add("evidence_noise.samples", List(e.samples));
  add("evidence_noise.increment_covariance", List(e.increment_covariance));
  return f;
}

std::string Shown(const std::string& value) {
  if (value.size() <= kShownValueChars) return value;
  return value.substr(0, kShownValueChars) + "…";
}

/// @throws InvalidArgument naming every field of `saved` that differs from `own`.
void CheckFingerprint(const Fingerprint& saved, const Fingerprint& own) {
  std::vector<std::string> differences;
  for (const Field& mine : own) {
    const auto it = std::find_if(saved.begin(), saved.end(),
                                 [&](const Field& s) { return s.name == mine.name; });
    if (it == saved.end()) {
      differences.push_back(mine.name + " missing (this pipeline: " + Shown(mine.value) + ")");
    } else if (it->value != mine.value) {
      differences.push_back(mine.name + " " + Shown(it->value) +
                            " (this pipeline: " + Shown(mine.value) + ")");
    }
  }
  for (const Field& s : saved) {
    const bool known =
        std::any_of(own.begin(), own.end(), [&](const Field& mine) { return mine.name == s.name; });
    if (!known) differences.push_back(s.name + " " + Shown(s.value) + " (unknown here)");
  }
  if (differences.empty()) return;
  std::string message = "pipeline state is of a pipeline built from other options: ";
  for (std::size_t k = 0; k < differences.size(); ++k) {
    message += (k > 0 ? "; " : "") + differences[k];
  }
  throw InvalidArgument(message);
}

template <class Archive>
void SaveFingerprint(Archive& ar, const Fingerprint& f) {
  ar(static_cast<std::uint64_t>(f.size()));
  for (const Field& field : f) ar(field.name, field.value);
}

template <class Archive>
Fingerprint LoadFingerprint(Archive& ar) {
  std::uint64_t size = 0;
  ar(size);
  Fingerprint f;
  for (std::uint64_t k = 0; k < size; ++k) {
    Field field;
    ar(field.name, field.value);
    f.push_back(std::move(field));
  }
  return f;
}

}  // namespace

std::string SavePipelineState(const FdiPipeline& pipeline) {
  std::string bytes(kHeaderBytes, '\0');
  std::memcpy(&bytes[0], kMagic, sizeof kMagic);
  PutLittleEndian(kPipelineStateVersion, 4, &bytes[kVersionAt]);
  StringSink sink(&bytes);
  std::ostream stream(&sink);
  {
    cereal::PortableBinaryOutputArchive ar(stream);
    SaveFingerprint(ar, FingerprintOf(pipeline));
    // SerializeState serves both directions; saving reads the members only.
    const_cast<FdiPipeline&>(pipeline).SerializeState(ar);
  }
  const std::size_t length = bytes.size() - kHeaderBytes;
  PutLittleEndian(length, 8, &bytes[kLengthAt]);
  PutLittleEndian(Checksum(bytes.data() + kHeaderBytes, length), 8, &bytes[kChecksumAt]);
  return bytes;
}

void RestorePipelineState(const std::string& bytes, FdiPipeline* pipeline) {
  if (pipeline == nullptr) throw InvalidArgument("RestorePipelineState: no pipeline given");
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw InvalidArgument("not a pipeline state: the bytes (" + std::to_string(bytes.size()) +
                          ") do not begin with \"FDIPSTAT\"");
  }
  const auto truncated_header = [&] {
    return InvalidArgument("pipeline state is truncated: " + std::to_string(bytes.size()) +
                           " bytes, not even its " + std::to_string(kHeaderBytes) + "-byte header");
  };
  if (bytes.size() < kLengthAt) throw truncated_header();
  const std::uint64_t version = GetLittleEndian(&bytes[kVersionAt], 4);
  if (version != kPipelineStateVersion) {
    throw InvalidArgument("pipeline state of format version " + std::to_string(version) +
                          "; this build reads version " + std::to_string(kPipelineStateVersion));
  }
  if (bytes.size() < kHeaderBytes) throw truncated_header();
  const std::uint64_t length = GetLittleEndian(&bytes[kLengthAt], 8);
  const std::size_t body = bytes.size() - kHeaderBytes;
  if (body < length) {
    throw InvalidArgument("pipeline state is truncated: " + std::to_string(body) + " of its " +
                          std::to_string(length) + " bytes");
  }
  if (body > length) {
    internal::MalformedState(std::to_string(body - length) + " bytes after the end of the state");
  }
  const std::uint64_t stored = GetLittleEndian(&bytes[kChecksumAt], 8);
  const std::uint64_t computed = Checksum(bytes.data() + kHeaderBytes, body);
  if (stored != computed) {
    throw InvalidArgument("pipeline state is corrupted: its checksum is " + Hex(stored) +
                          ", its bytes give " + Hex(computed));
  }
  MemorySource source(bytes.data() + kHeaderBytes, body);
  std::istream stream(&source);
  try {
    cereal::PortableBinaryInputArchive ar(stream);
    CheckFingerprint(LoadFingerprint(ar), FingerprintOf(*pipeline));
    // Into a copy: a state that fails half-way leaves the pipeline as it was.
    FdiPipeline restored(*pipeline);
    restored.SerializeState(ar);
    const std::streamsize left = source.in_avail();
    if (left > 0) {
      internal::MalformedState(std::to_string(left) + " bytes after the end of the state");
    }
    *pipeline = std::move(restored);
  } catch (const cereal::Exception& e) {
    throw InvalidArgument(std::string("pipeline state is truncated or malformed: ") + e.what());
  }
}

}  // namespace fdi::pipeline
