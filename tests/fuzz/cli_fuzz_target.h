#pragma once
/// The command-line fuzzer's entry point (cli_fuzzer.cpp), shared with
/// tests/fuzz_regression_test.cpp: the bytes are an argument vector, words
/// separated by NUL bytes (at most kMaxWords words of kMaxWordBytes bytes),
/// run by RunCommandLine as `dribble WORDS...` in an empty working folder
/// (relative paths name nothing) with DRIBBLE_PYTHON=/bin/false (plot
/// starts no Python). The oracle is fuzz_oracle.h: a documented exit code,
/// never a raw library error.
#include <cstddef>
#include <string>
#include <vector>

namespace dribble::fuzz {

inline constexpr std::size_t kMaxWords = 24;
inline constexpr std::size_t kMaxWordBytes = 256;

/// The argument vector of `bytes` (without argv[0]).
std::vector<std::string> FuzzArguments(const std::string& bytes);

/// Returns the exit code (-1: an exception main() reports as exit 1);
/// throws FuzzBug for what the oracle calls a bug.
int RunCliFuzzInput(const std::string& bytes);

}  // namespace dribble::fuzz
