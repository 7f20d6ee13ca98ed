// Frame ranges in the OpenImageIO / render-farm syntax (glint/bake/frame_range.hpp).
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "glint/bake/frame_range.hpp"
#include "glint/error.hpp"

using namespace glint;

namespace {

std::vector<int> iota(int first, int last, int step = 1) {
    std::vector<int> v;
    for (int f = first; f <= last; f += step) v.push_back(f);
    return v;
}

std::vector<int> concat(std::initializer_list<std::vector<int>> parts) {
    std::vector<int> v;
    for (const auto& p : parts) v.insert(v.end(), p.begin(), p.end());
    return v;
}

// The diagnostic of a rejected range (fails the test when it is accepted).
Diagnostic rejection(const std::string& text, const std::string& option = "--frames") {
    try {
        const std::vector<int> frames = parseFrameRange(text, option);
        ADD_FAILURE() << "\"" << text << "\" was accepted (" << frames.size() << " frames)";
    } catch (const InputError& e) {
        EXPECT_EQ(e.diagnostics().size(), 1u);
        return e.diagnostics().front();
    }
    return {};
}

}  // namespace

TEST(FrameRange, ParsesSingleFramesRangesAndSteps) {
    EXPECT_EQ(parseFrameRange("42"), std::vector<int>{42});
    EXPECT_EQ(parseFrameRange("0"), std::vector<int>{0});
    EXPECT_EQ(parseFrameRange("1-240"), iota(1, 240));
    EXPECT_EQ(parseFrameRange("1-240x2"), iota(1, 239, 2));
    EXPECT_EQ(parseFrameRange("1-10x4"), (std::vector<int>{1, 5, 9}));   // the end need not be on the step
    EXPECT_EQ(parseFrameRange("1-10x100"), std::vector<int>{1});
    EXPECT_EQ(parseFrameRange("7-7"), std::vector<int>{7});
    EXPECT_EQ(parseFrameRange("1,5,10-20"), concat({{1, 5}, iota(10, 20)}));
    EXPECT_EQ(parseFrameRange("1001-1100"), iota(1001, 1100));
    EXPECT_EQ(parseFrameRange("0001-0003"), iota(1, 3));   // leading zeros are fine
    EXPECT_EQ(parseFrameRange(" 1 , 3-4\t"), (std::vector<int>{1, 3, 4}));
}

TEST(FrameRange, NegativeFrames) {
    EXPECT_EQ(parseFrameRange("-3"), std::vector<int>{-3});
    EXPECT_EQ(parseFrameRange("-10-10"), iota(-10, 10));
    EXPECT_EQ(parseFrameRange("-5--1"), iota(-5, -1));
    EXPECT_EQ(parseFrameRange("-10--2x4"), (std::vector<int>{-10, -6, -2}));
    EXPECT_EQ(parseFrameRange("-2147483648--2147483647"), (std::vector<int>{-2147483647 - 1, -2147483647}));
    EXPECT_EQ(parseFrameRange("2147483646-2147483647x5"), std::vector<int>{2147483646});
}

TEST(FrameRange, KeepsTheWrittenOrderAndDropsRepeats) {
    EXPECT_EQ(parseFrameRange("10-12,1-3,11"), (std::vector<int>{10, 11, 12, 1, 2, 3}));
    EXPECT_EQ(parseFrameRange("5,5,5"), std::vector<int>{5});
    EXPECT_EQ(parseFrameRange("1-10x2,1-10"), concat({iota(1, 9, 2), {2, 4, 6, 8, 10}}));
}

TEST(FrameRange, AcceptsAMillionFrames) {
    const std::vector<int> f = parseFrameRange("1-1000000");
    ASSERT_EQ(f.size(), 1000000u);
    EXPECT_EQ(f.front(), 1);
    EXPECT_EQ(f.back(), 1000000);
    EXPECT_EQ(parseFrameRange("1-1999999x2").size(), 1000000u);
}

TEST(FrameRange, RejectsDescendingRanges) {
    const Diagnostic d = rejection("1,10-1");
    EXPECT_EQ(d.file, "");
    EXPECT_EQ(d.where, "--frames");
    EXPECT_NE(d.message.find("\"10-1\""), std::string::npos) << d.message;
    EXPECT_NE(d.message.find("descending"), std::string::npos) << d.message;
    EXPECT_NE(d.message.find("1-10"), std::string::npos) << d.message;   // says what to write
    EXPECT_NE(rejection("-1--5").message.find("descending"), std::string::npos);
}

TEST(FrameRange, RejectsBadSteps) {
    for (const char* text : {"1-10x0", "1-10x-2"}) {
        const Diagnostic d = rejection(text);
        EXPECT_EQ(d.where, "--frames");
        EXPECT_NE(d.message.find(std::string("\"") + text + "\""), std::string::npos) << d.message;
        EXPECT_NE(d.message.find("step"), std::string::npos) << d.message;
    }
    EXPECT_NE(rejection("5x2").message.find("step needs a range"), std::string::npos);
    EXPECT_NE(rejection("1-10x").message.find("step"), std::string::npos);
    EXPECT_NE(rejection("1-10x2x3").message.find("unexpected 'x'"), std::string::npos);
}

TEST(FrameRange, RejectsLettersAndStrayCharacters) {
    struct Case {
        const char* text;
        const char* quoted;   // the part the message must quote
        const char* what;
    };
    for (const Case& c : {Case{"1-1a0", "\"1-1a0\"", "'a'"}, Case{"abc", "\"abc\"", "'a'"},
                          Case{"1,2,three", "\"three\"", "'t'"}, Case{"1.5", "\"1.5\"", "'.'"},
                          Case{"+3", "\"+3\"", "'+'"}, Case{"1 - 3", "\"1 - 3\"", "a space"},
                          Case{"--3", "\"--3\"", "'-'"}, Case{"1-2-3", "\"1-2-3\"", "'-'"},
                          Case{"1-", "\"1-\"", "last frame"}, Case{"-", "\"-\"", "frame number"}}) {
        const Diagnostic d = rejection(c.text);
        EXPECT_EQ(d.where, "--frames") << c.text;
        EXPECT_NE(d.message.find(c.quoted), std::string::npos) << c.text << ": " << d.message;
        EXPECT_NE(d.message.find(c.what), std::string::npos) << c.text << ": " << d.message;
    }
}

TEST(FrameRange, RejectsEmptyTextAndEmptyItems) {
    EXPECT_NE(rejection("").message.find("empty frame range"), std::string::npos);
    EXPECT_NE(rejection("  ").message.find("empty frame range"), std::string::npos);
    EXPECT_NE(rejection("1,5,").message.find("ends with a comma"), std::string::npos);
    EXPECT_NE(rejection(",1").message.find("starts with a comma"), std::string::npos);
    const Diagnostic d = rejection("1,,5");
    EXPECT_NE(d.message.find("empty item"), std::string::npos) << d.message;
    EXPECT_NE(d.message.find("\"1,,5\""), std::string::npos) << d.message;
    EXPECT_NE(rejection(",").message.find("comma"), std::string::npos);
}

TEST(FrameRange, RejectsOverflowAndTooManyFrames) {
    for (const char* text : {"2147483648", "-2147483649", "1-99999999999999999999999", "1-10x2147483648"}) {
        const Diagnostic d = rejection(text);
        EXPECT_NE(d.message.find("out of range"), std::string::npos) << text << ": " << d.message;
    }
    Diagnostic d = rejection("1-1000001");
    EXPECT_NE(d.message.find("more than the 1000000 frames"), std::string::npos) << d.message;
    EXPECT_NE(d.message.find("\"1-1000001\""), std::string::npos) << d.message;
    // Counted as listed: repeats count too, so the parse never does unbounded work.
    d = rejection("1-600000,1-600000");
    EXPECT_NE(d.message.find("1200000"), std::string::npos) << d.message;
    EXPECT_NE(rejection("-2147483648-2147483647").message.find("more than"), std::string::npos);
}

TEST(FrameRange, ErrorsNameTheOptionGiven) {
    EXPECT_EQ(rejection("10-1", "--chunk").where, "--chunk");
    EXPECT_EQ(rejection("", "frames").where, "frames");
    try {
        parseFrameRange("x", "--frames");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("--frames: ", 0), 0u) << e.what();
    }
}

TEST(FrameRange, FormatsCompactly) {
    EXPECT_EQ(formatFrameRange(std::vector<int>{}), "");
    EXPECT_EQ(formatFrameRange(std::vector<int>{7}), "7");
    EXPECT_EQ(formatFrameRange(iota(1, 240)), "1-240");
    EXPECT_EQ(formatFrameRange(iota(1, 239, 2)), "1-239x2");
    EXPECT_EQ(formatFrameRange(std::vector<int>{1, 2}), "1,2");
    EXPECT_EQ(formatFrameRange(std::vector<int>{1, 2, 3, 4, 7, 9, 11, 20}), "1-4,7-11x2,20");
    EXPECT_EQ(formatFrameRange(std::vector<int>{5, 4, 3}), "5,4,3");
    EXPECT_EQ(formatFrameRange(iota(-5, -1)), "-5--1");
    EXPECT_EQ(formatFrameRange(concat({iota(10, 20), {1, 5}})), "10-20,1,5");
}

TEST(FrameRange, FormatThenParseGivesTheFramesBack) {
    const std::vector<std::vector<int>> lists = {
        iota(1, 240),
        concat({iota(1001, 1100, 3), {5, -7, 2000}, iota(-20, -10)}),
        {2147483647, -2147483647 - 1, 0},
        concat({{3, 1}, iota(4, 9, 5), {100, 90, 80}}),
    };
    for (const auto& frames : lists) {
        const std::string text = formatFrameRange(frames);
        EXPECT_EQ(parseFrameRange(text), frames) << text;
    }
    for (const char* text : {"1-240x2", "1,5,10-20", "-10-10", "1001-1240x8,1,2"}) {
        const std::vector<int> frames = parseFrameRange(text);
        EXPECT_EQ(parseFrameRange(formatFrameRange(frames)), frames) << text;
    }
}
