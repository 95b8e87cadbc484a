// --version of the command-line tools: the tool's version and the stream versions it handles.
#pragma once

#include <cstdio>

#ifndef D3DMC_TOOL_VERSION
#error "D3DMC_TOOL_VERSION is set by the d3dmc_cli target"
#endif

namespace d3dmc::cli {

// Prints "TOOL VERSION" and, when streams is not null, a line such as
// "streams: reads d3dmc 1.0, 1.1, 1.2" (versions 1.0 to 1.max_minor).
inline void print_version(const char* tool, const char* streams = nullptr, int max_minor = 0) {
  std::printf("%s %s\n", tool, D3DMC_TOOL_VERSION);
  if (streams) {
    std::printf("streams: %s d3dmc", streams);
    for (int minor = 0; minor <= max_minor; ++minor) std::printf("%s 1.%d", minor ? "," : "", minor);
    std::printf("\n");
  }
}

}  // namespace d3dmc::cli
