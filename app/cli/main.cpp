// spinpaint-cli: headless spin transformations (Crane, Pinkall, Schröder 2011) of OBJ meshes.
// Exit codes: 0 ok, 2 usage, 3 bad input, 4 solve failed, 5 output could not be written.
//
// The command table: each command is one file (cmd_*.cpp) with its run function and its usage lines here.

#include "cli.h"
#include "huge_page_heap.h"

#include "spin/base/version.h"
#include "spin/solver/variants.h"

#include <iostream>
#include <new>
#include <string>

namespace spin::cli {
namespace {

struct Command {
  const char* name;
  int (*run)(int argc, char** argv);
  const char* usage; // lines after "usage:", each starting with "  spinpaint-cli NAME"; @VARIANTS@: the
                     // solver variants from their table
};

const Command kCommands[] = {
    {"apply", cmdApply,
     "  spinpaint-cli apply IN.obj -o OUT.obj|OUT.ply|OUT.glb (--rho-image IMG [--scale S] | --rho-file F |\n"
     "                --rho-const C) [--ply-colors rho|q]\n"
     "                [--variant @VARIANTS@] [--place original|unit] [--tolerance T]\n"
     "                [--max-iterations N] [--boundary free|keep|rotate:DEGREES|flatten|file:PATH|mesh:PATH]\n"
     "                [--boundary-edges soft|exact|weighted:K] [--boundary-tangent central|outgoing]\n"
     "                [--repair [the repair options]] [--largest-part] [--ordering-cache FOLDER|default] [--json]\n"},
#ifdef SPIN_HAVE_RENDER
    {"render", cmdRender,
     "  spinpaint-cli render IN.obj -o OUT.png [--deformed-with] [the apply options: --rho-image IMG | --rho-file F |\n"
     "                --rho-const C, --scale, --variant, --place, --tolerance] [--view "
     "texture|checker|grid|rho|qc|shaded|flat]\n"
     "                [--surface original|deformed|both] [--wireframe] [--size WxH] [--azimuth A] [--elevation E]\n"
     "                [--ortho] [--uv-scale S] [--clamp] [--transparent]\n"},
#endif
    {"filter", cmdFilter,
     "  spinpaint-cli filter IN.obj (--rho-image IMG [--scale S] | --rho-file F | --displacement-image IMG "
     "[--amplitude A])\n"
     "                -o RHO.txt\n"
     "                [--lowpass T | --highpass T | --unsharp AMOUNT,T] [--clamp MIN,MAX] [--gain G] [--invert] "
     "[--json]\n"},
    {"spectrum", cmdSpectrum, "  spinpaint-cli spectrum IN.obj [--count K] [--spheres PREFIX] [--json]\n"},
    {"project", cmdProject,
     "  spinpaint-cli project ORIGINAL.obj DEFORMED.obj -o OUT.obj [--blend T] [--variant V] [--tolerance T]\n"
     "                [--max-iterations N] [--json]\n"},
    {"flow", cmdFlow,
     "  spinpaint-cli flow IN.obj --steps N --dt T -o PREFIX [--boundary B] [--tolerance T] [--json]\n"},
    {"validate", cmdValidate,
     "  spinpaint-cli validate -o FOLDER [--boundary-only] [--json]   (Figures 8 and 12 as CSV, PNG plots with\n"
     "                gnuplot; Figures 7, 15, 16 bottom, 17: meshes, targets, results and editor scripts)\n"},
    {"stats", cmdStats, "  spinpaint-cli stats ORIGINAL.obj DEFORMED.obj [--json]\n"},
    {"info", cmdInfo, "  spinpaint-cli info IN.obj [--json]\n"},
    {"repair", cmdRepair,
     "  spinpaint-cli repair IN.obj -o OUT.obj [--report REPORT.json] [--weld] [--weld-tolerance T] [--largest-part]\n"
     "                [--min-part-faces N] [--area-threshold T] [--json]\n"},
    {"generate", cmdGenerate,
     "  spinpaint-cli generate uv-sphere|icosphere|cube-sphere [--resolution N] -o OUT.obj\n"
     "  spinpaint-cli generate bumps-image [--resolution PIXELS] -o OUT.png\n"
     "  spinpaint-cli generate demo [--resolution N] -o FOLDER   (demo.obj, demo.mtl, demo_texture.png, "
     "demo_rho.png, demo_cap.obj)\n"},
};

// A command's usage lines with the variants' names filled in.
std::string usageOf(const Command& c) {
  std::string u = c.usage;
  const std::string mark = "@VARIANTS@";
  for (size_t at = u.find(mark); at != std::string::npos; at = u.find(mark, at))
    u.replace(at, mark.size(), variantChoices());
  return u;
}

} // namespace

const std::string& usageText() {
  static const std::string text = [] {
    std::string t = "usage:\n";
    for (const Command& c : kCommands) t += usageOf(c);
    t += "  spinpaint-cli --help | --version   (COMMAND --help: that command's usage)\n\n"
         "IN.obj is any mesh file read: OBJ, PLY, STL, OFF, glTF 2.0 (.gltf, .glb), told from its content; an\n"
         "output mesh is written as its extension says: .obj, .ply or .glb (docs/formats.md)\n\nexit codes: 0 ok, 2 "
         "usage, 3 "
         "bad input, 4 solve failed, 5 output could not be "
         "written\n";
    return t;
  }();
  return text;
}

} // namespace spin::cli

int main(int argc, char** argv) {
  spin::app::rerunWithHugePageHeap(argv);
  using namespace spin::cli;
  if (argc < 2) return usageError("no command");
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") return std::cout << usageText(), kExitOk;
  if (name == "--version") return std::cout << "spinpaint-cli " << spin::kVersion << "\n", kExitOk;
  for (const Command& c : kCommands) {
    if (name != c.name) continue;
    for (int i = 2; i < argc; ++i) // every command answers --help with its usage
      if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h")
        return std::cout << "usage:\n" << usageOf(c), kExitOk;
    try {
      return c.run(argc, argv);
    } catch (const std::bad_alloc&) {
      return fail(kExitSolveFailed, "out of memory");
    } catch (const std::exception& e) {
      return fail(kExitSolveFailed, std::string("internal error: ") + e.what());
    }
  }
  return usageError("unknown command '" + name + "'");
}
