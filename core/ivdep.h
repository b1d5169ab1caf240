// The loop that follows has no dependence between its iterations: GCC may vectorise it (ivdep).
// For the hot per-pixel loops whose branch-free bodies are written for it. Clang needs no hint
// (and with one it warns where it does not vectorise, as at the sanitizer build's -O1).
#pragma once

#if defined(__clang__)
#define VWC_IVDEP
#else
#define VWC_IVDEP _Pragma("GCC ivdep")
#endif
