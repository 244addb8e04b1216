// scene_fuzz -- libFuzzer target: the bytes as a scene file.
//
// parse_scene (JSON reader, numbers, objects, hulls, validate_scene), then, for small scenes,
// validate_scene again and general_position_report. Every std::exception is an answer (bad input
// is refused with Scene_error, Error, ...); only signals, sanitizer reports, leaks and timeouts
// are findings. Mesh paths resolve against a fresh empty directory, so "mesh" keys only reach the
// "cannot open" paths here (mesh_fuzz covers the readers). docs/reliability.md.
#include "penumbra/io.h"
#include "penumbra/scene.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>

namespace {

const std::string& empty_dir() {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/penumbra-scene-fuzz-XXXXXX";
    const char* d = mkdtemp(tmpl);
    return std::string(d ? d : "/nonexistent");
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    penumbra::Scene scene = penumbra::parse_scene(text, "<fuzz>", empty_dir());
    std::size_t vertices = 0;
    for (const auto& o : scene.objects) vertices += o.shape.vertices.size();
    if (scene.objects.size() <= 8 && vertices <= 64) {
      penumbra::validate_scene(scene);
      (void)penumbra::general_position_report(scene, 20, 64);
    }
  } catch (const std::exception&) {
    // an answer, not a finding
  }
  return 0;
}
