#include "convert_command.h"

#include <fmt/core.h>

#include "compare_command.h"
#include "exit_status.h"
#include "io/image_io.h"
#include "render_command.h"

namespace tray {

int run_convert(const ConvertArgs& args) {
  return exit_status_of([&] {
    if (args.outputs.empty()) throw InputError("tray convert: no output given (-o)");
    for (const auto& o : args.outputs) image_format_for(o);  // every format known before anything is read
    const Display display = display_of(args.exposure, args.tonemap, args.color_space);
    const Image img = read_any_image(args.input);
    for (const auto& o : args.outputs) {
      write_image(o, img, args.exr_float32, display);
      fmt::print(stderr, "tray: wrote {}\n", o);
    }
    return 0;
  });
}

}  // namespace tray
