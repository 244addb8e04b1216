// mesh_fuzz -- libFuzzer target: the bytes as a mesh file.
//
// io.h has no public mesh reader, so the bytes are written to a file with each mesh extension
// (.off and .obj: penumbra's exact text readers, falling back to CGAL's for binary OFF and the
// like; .ply and .stl: CGAL's readers) and read through a scene that names it as an occluder's
// "mesh" under a fixed square light. Every std::exception is an answer; only signals, sanitizer
// reports, leaks and timeouts are findings. docs/reliability.md.
#include "penumbra/io.h"
#include "penumbra/scene.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace {

const std::string& work_dir() {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/penumbra-mesh-fuzz-XXXXXX";
    const char* d = mkdtemp(tmpl);
    if (!d) std::abort();
    return std::string(d);
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const char* const extensions[] = {".off", ".obj", ".ply", ".stl"};
  for (const char* ext : extensions) {
    const std::string name = std::string("mesh") + ext;
    const std::string path = work_dir() + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) std::abort();
    if (size && std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
    const std::string scene =
        "{\"objects\": [{\"name\": \"L\", \"light\": true, \"vertices\": [[-1, -1, 100], [1, -1, 100], [1, 1, 100], [-1, 1, 100]]},"
        " {\"name\": \"M\", \"mesh\": \"" + name + "\"}]}";
    try {
      (void)penumbra::parse_scene(scene, "<fuzz>", work_dir());
    } catch (const std::exception&) {
      // an answer, not a finding
    }
  }
  return 0;
}
