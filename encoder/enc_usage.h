// d3dmc-enc's help: every option, what it does and its default, and the exit statuses.
#pragma once

namespace d3dmc::enc_cli {

extern const char* const kUsage;

}  // namespace d3dmc::enc_cli
