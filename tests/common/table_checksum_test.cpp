// XXH64 against reference values (computed with the xxHash library 0.8.1, Debian libxxhash0, and the
// published XXH64("") = ef46db3751d8e999), covering the < 4, < 32 and >= 32 byte paths and a seed.
#include <catch2/catch.hpp>

#include <string>

#include "common/table/table_io.h"
#include "common/hash.h"

using vasotone::hash::xxh64;

TEST_CASE("xxh64 matches the reference implementation") {
  auto h = [](const std::string& s, std::uint64_t seed = 0) { return xxh64(s.data(), s.size(), seed); };
  CHECK(h("") == 0xef46db3751d8e999ULL);
  CHECK(h("a") == 0xd24ec4f1a98c6e5bULL);
  CHECK(h("abc") == 0x44bc2cf5ad770999ULL);
  CHECK(h("Nobody inspects the spammish repetition") == 0xfbcea83c8a378bf1ULL);
  std::string block;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 256; ++c) block += static_cast<char>(c);
  CHECK(h(block + "xyz") == 0xe921a1b45bd779f8ULL);
  CHECK(h("abc", 2654435761ULL) == 0x1318df30094a85fdULL);
}
