// Inputs found by the scene fuzzer (scripts/fuzz.sh) and the shipped scenes: each either loads
// or is refused with a one-line InputError; nothing else escapes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "crownsph/error.hpp"
#include "crownsph/scene/scene.hpp"

namespace fs = std::filesystem;

TEST(FuzzRegressions, EveryInputLoadsOrGivesOneLineError) {
  std::size_t files = 0, refused = 0;
  for (const char* dir : {"tests/fuzz_regressions", "cases"}) {
    for (const auto& e : fs::directory_iterator(fs::path(CROWNSPH_SOURCE_DIR) / dir)) {
      if (!e.is_regular_file() || e.path().filename() == "README.md") continue;
      std::ifstream in(e.path(), std::ios::binary);
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      ++files;
      try {
        crownsph::load_scene_text(text, e.path().filename().string());
      } catch (const crownsph::InputError& err) {
        ++refused;
        EXPECT_EQ(std::string(err.what()).find('\n'), std::string::npos) << e.path();
      } catch (const std::exception& err) {
        ADD_FAILURE() << e.path() << ": escaped " << err.what();
      }
    }
  }
  EXPECT_GE(files, 9u);    // 8 shipped scenes and at least one kept crash input
  EXPECT_GE(refused, 1u);  // the crash inputs are not scenes
}

TEST(FuzzRegressions, InvalidUtf8IsRefusedWithItsLine) {
  try {
    crownsph::load_scene_text("title = 'ok'\nx = '\xff\xff'\n", "u.toml");
    FAIL() << "accepted invalid UTF-8";
  } catch (const crownsph::InputError& e) {
    EXPECT_STREQ(e.what(), "u.toml:2: (syntax): the file is not valid UTF-8");
  }
}

TEST(FuzzRegressions, DeepNestingIsRefusedBracketsInStringsAreNot) {
  const std::string deep =
      "title = 'x'\n\ntimes = " + std::string(40, '[') + std::string(40, ']') + "\n";
  try {
    crownsph::load_scene_text(deep, "n.toml");
    FAIL() << "accepted 40 levels of nesting";
  } catch (const crownsph::InputError& e) {
    EXPECT_STREQ(e.what(), "n.toml:3: (syntax): arrays or tables nested more than 32 deep");
  }
  // Brackets inside strings and comments do not count (the scene fails later, for lack of
  // tables, not for nesting).
  const std::string quoted =
      "# " + std::string(40, '[') + "\ntitle = \"" + std::string(40, '[') + "\"\n";
  try {
    crownsph::load_scene_text(quoted, "q.toml");
  } catch (const crownsph::InputError& e) {
    EXPECT_EQ(std::string(e.what()).find("nested"), std::string::npos) << e.what();
  }
}
