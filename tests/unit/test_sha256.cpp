// glint::Sha256: the test vectors of FIPS 180-4's examples, updates split anywhere, and
// files against sha256sum (coreutils).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "glint/error.hpp"
#include "glint/io/sha256.hpp"
#include "test_support.hpp"

namespace glint {
namespace {

TEST(Sha256, StandardVectors) {
    EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(sha256Hex(std::string(1000000, 'a')),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, SplitUpdatesGiveTheSameDigest) {
    std::string text;
    for (int i = 0; i < 300; ++i) text += static_cast<char>((i * 37 + 11) & 0xFF);
    const std::string whole = sha256Hex(text);
    for (const std::size_t cut : {std::size_t(1), std::size_t(55), std::size_t(56), std::size_t(64), std::size_t(65),
                                  std::size_t(200)}) {
        Sha256 h;
        h.update(std::string_view(text).substr(0, cut));
        h.update(std::string_view(text).substr(cut));
        EXPECT_EQ(h.hex(), whole) << "cut at " << cut;
    }
}

TEST(Sha256, FilesMatchSha256sum) {
    const auto dir = test::scratchDir("sha256");
    const auto file = dir / "bytes.bin";
    {
        std::ofstream out(file, std::ios::binary);
        for (int i = 0; i < 200000; ++i) out.put(static_cast<char>((i * 131 + i / 7) & 0xFF));
    }
    const test::CliRun r = test::runCommand("sha256sum " + file.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(sha256OfFile(file), r.output.substr(0, 64));
    EXPECT_THROW(sha256OfFile(dir / "missing.bin"), InputError);
}

}  // namespace
}  // namespace glint
