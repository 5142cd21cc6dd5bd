// A fuzz target: LLVMFuzzerTestOneInput runs one reader on arbitrary bytes. A reader may refuse the
// input with any std::exception (a clear error); it must never crash, hang, leak or read out of
// bounds (an ASan build and libFuzzer find those). Built either with clang's -fsanitize=fuzzer
// (IMUBENCH_LIBFUZZER=ON) or with mutation_driver.cpp, the seeded mutation driver that ctest runs
// for a fixed number of mutants (labels unit and fuzz).
#pragma once

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
