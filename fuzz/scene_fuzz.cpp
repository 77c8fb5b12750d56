// libFuzzer target over the scene reader and validator: every input must either load or be
// refused with an InputError (the one-line file:line: key: message). Anything else - another
// exception, a crash, a sanitizer report - is a bug. Run it with scripts/fuzz.sh.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "crownsph/error.hpp"
#include "crownsph/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    crownsph::load_scene_text(text, "fuzz.toml");
  } catch (const crownsph::InputError& e) {
    const std::string msg = e.what();
    if (msg.find('\n') != std::string::npos) {
      std::fprintf(stderr, "multi-line error: %s\n", msg.c_str());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "escaped exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
