#pragma once
// The project's hash functions, in one place (issue 28 item 6). Each has one use and one reason:
// - FNV-1a 64: short texts (the parameter hash of a table, common/table/table_io.h; the sensitivity checkpoint's
//   input keys; the table builder's checkpoint records). Fast, simple, and stable across versions: the hashes
//   are stored in files and compared.
// - XXH64: the data checksum of table files (common/table/table_checksum.h), gigabytes of datasets.
// - SHA-256 (FIPS 180-4): the identity of a table file in `check consistency` reports, comparable with
//   `sha256sum`.
// Reference values of all three are tested (tests/common/table_checksum_test.cpp,
// tests/verification/consistency/consistency_core_test.cpp).
#include <cstddef>
#include <cstdint>
#include <string>

namespace vasotone::hash {

std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t seed = 0xcbf29ce484222325ULL);
std::string fnv1a_hex(const std::string& text);  // 16 hex digits

std::uint64_t xxh64(const void* data, std::size_t bytes, std::uint64_t seed = 0);

std::string sha256_hex(const std::string& bytes);  // 64 hex digits
// SHA-256 of a file; InputError if it is not a regular file or cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace vasotone::hash
