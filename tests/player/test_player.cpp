// glint-player under Xvfb: it opens a GLFW window, plays frames and saves the last one.
#include <gtest/gtest.h>

#include <filesystem>

#include "glint/io/image.hpp"
#include "../unit/test_support.hpp"

namespace fs = std::filesystem;
using namespace glint;

namespace {

// Under the sanitizer pass, glfwTerminate unloads Mesa's GLX driver, and LeakSanitizer
// then reports two 56-byte blocks the driver keeps, attributed to an unloaded module (so
// no suppression can name them). Leak checking of the renderer's own code runs in the
// unit tests on EGL; here only the player process skips it.
const std::string kXvfb = "ASAN_OPTIONS=\"${ASAN_OPTIONS:-}:detect_leaks=0\" xvfb-run -a -s \"-screen 0 1024x768x24\" ";

TEST(Player, PlaysFramesAndSavesTheLastOne) {
    const fs::path dir = test::scratchDir("player");
    const fs::path shot = dir / "player.png";
    const auto r = test::runCommand(kXvfb + GLINT_PLAYER_PATH + " " + (test::resourceDir() / "angel_ring_animated.json").string() +
                                    " --size 240x180 --frames 5 --screenshot " + shot.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("OpenGL"), std::string::npos) << r.output;
    const StoredImage img = readStoredImage(shot);
    ASSERT_EQ(img.width, 240);
    ASSERT_EQ(img.height, 180);
    // The hair is there (not only background) and so is the white ring.
    int ring = 0, background = 0;
    const float bg = img.at(0, 0, 0);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            if (img.at(x, y, 0) > 0.95f && img.at(x, y, 1) > 0.95f && img.at(x, y, 2) > 0.95f) ++ring;
            if (img.at(x, y, 0) == bg) ++background;
        }
    EXPECT_GT(ring, 100);
    EXPECT_LT(background, img.width * img.height * 3 / 4);
}

TEST(Player, BadInputExitsWithUsage) {
    const auto r = test::runCommand(kXvfb + GLINT_PLAYER_PATH + " " + (test::dataDir() / "presets" / "bad_version.json").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("bad_version.json"), std::string::npos) << r.output;
    const auto s = test::runCommand(kXvfb + GLINT_PLAYER_PATH + " " + (test::resourceDir() / "angel_ring.json").string() +
                                    " --frames 2 --screenshot x.jpg");
    EXPECT_EQ(s.code, 2) << s.output;
}

}  // namespace
