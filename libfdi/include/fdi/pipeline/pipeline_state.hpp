#pragma once

#include <cstdint>
#include <string>

#include "fdi/pipeline/fdi_pipeline.hpp"

namespace fdi::pipeline {

/// The version of the bytes SavePipelineState writes; RestorePipelineState reads this one only.
inline constexpr std::uint32_t kPipelineStateVersion = 1;

/// The pipeline's whole mutable state after its last frame (every member that a later Step
/// reads, FdiPipeline::SerializeState), as bytes: an RSU hands a platoon's monitoring over to
/// the next one, which continues it with no warm-up. The bytes are a 28-byte header — "FDIPSTAT",
/// the format version (4 bytes), the archive's length and its checksum (8 bytes each: 64-bit
/// FNV-1a over the archive's 8-byte words, the last zero-padded; all little-endian) — then a
/// cereal portable binary archive (either byte order) of a fingerprint of the options and of the
/// state. Doubles are kept bit for bit (NaN, ±inf).
std::string SavePipelineState(const FdiPipeline& pipeline);

/// Restores a state SavePipelineState wrote into a pipeline built from the same options: the
/// pipeline then steps exactly (bit for bit) as the saved one would have, and its snapshot()
/// reads what the saved one's did.
/// @throws fdi::InvalidArgument with a message that says what is wrong if the bytes are not a
///         pipeline state, are truncated, corrupted (the checksum) or malformed (a length, an
///         index or a flag out of range), are of another format version, or come
///         from a pipeline built from other options (the fingerprint: the vehicle count, the
///         channels and their vehicles, the period, the detector, the thresholds, every option
///         the pipeline reads; the message names each that differs, with both values). A
///         failed restore leaves the pipeline unchanged. The checksum refuses bytes changed on
///         the way; the values of a state are otherwise trusted as SavePipelineState wrote them
///         (a forged state of consistent structure but inconsistent values is not detected).
void RestorePipelineState(const std::string& bytes, FdiPipeline* pipeline);

}  // namespace fdi::pipeline
