#pragma once
// HAPNAV_VECTOR_CLONES before a function with vectorisable loops: on x86-64 GCC also builds an
// AVX2 clone of it and picks it at load time where the CPU has it (the build targets plain
// x86-64). GCC's avx2 target enables no fused multiply-add, so float code gives the same bits in
// both clones. No clones in sanitizer builds: their ifunc resolvers run during relocation, before
// the sanitizer runtime is set up; there the kernel stays a function of its own (noinline), so
// that its __restrict parameters still let GCC vectorise it rather than the caller it would be
// inlined into.

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define HAPNAV_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#elif defined(__GNUC__)
#define HAPNAV_VECTOR_CLONES __attribute__((noinline))
#else
#define HAPNAV_VECTOR_CLONES
#endif
