#pragma once

#include <CLI/CLI.hpp>
#include <string>

// Checks of command-line values that CLI11 2.1's own validators do not make, shared by the fdi
// tool and the services (target fdi::option_checks). CLI::Range and CLI::PositiveNumber let
// NaN through (every comparison with it is false), and an unsigned option takes "-1" as
// 2^64 − 1. A refused value fails the parse with CLI11's message, "--NAME: <why>", and every
// program of the project exits with status 2 on it.
namespace fdi::cli {

/// The longest time a time option takes [s]: 10^9 s (about 31.7 years). A longer one would
/// overflow the nanosecond clocks the programs wait on.
inline constexpr double kMaxOptionSeconds = 1e9;

/// A finite number in [min, max]; NaN and ±Inf are refused.
CLI::Validator FiniteRange(double min, double max);
/// A positive finite number (a time scale, a rate without an upper bound).
CLI::Validator PositiveFinite();
/// A time [s] that must be positive: finite, in (0, kMaxOptionSeconds].
CLI::Validator PositiveSeconds();
/// A time [s] that may be zero: finite, in [0, kMaxOptionSeconds].
CLI::Validator NonNegativeSeconds();
/// A random seed: a decimal integer in [0, 2^64 − 1] (no sign, no exponent).
CLI::Validator SeedValue();
/// The names --log-level takes: trace, debug, info, warn, error, critical, off. (spdlog's
/// from_str turns any other name into "off", which silenced a service.)
CLI::Validator LogLevelName();

/// The message a check gives for `text`, "" if it passes (for tests and hand-made checks).
std::string CheckFiniteRange(const std::string& text, double min, double max, bool min_exclusive);
std::string CheckSeed(const std::string& text);

}  // namespace fdi::cli
