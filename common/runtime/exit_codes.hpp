#pragma once

namespace shipauto::runtime {

// Exit codes of every shipauto program (docs/ARCHITECTURE.md "Runtime").
inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntimeFailure = 1;
inline constexpr int kExitBadConfig = 2;  // bad configuration or arguments; nothing started

}  // namespace shipauto::runtime
