#pragma once
// The x86 vector intrinsics of the kernels (contact_kernel.cpp, random_batch.cpp), where the
// compiler has them. GCC 12's AVX-512 shuffles pass _mm512_undefined_*() to their masked
// builtins, which warns falsely at every use.
#if defined(__x86_64__) && defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#endif
