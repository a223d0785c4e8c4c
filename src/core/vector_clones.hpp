// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The loops written to be vectorised (the law's sweep, the spheres' orientation step) are compiled by GCC for
// AVX-512, AVX2 and baseline x86-64, and glibc's resolver picks one when the program loads. With IEEE arithmetic
// in every lane and no FP contraction the three give the same bits. Clang builds (the fuzz targets), sanitizer
// builds (CORDEM_NO_VECTOR_CLONES: three instrumented copies take minutes to compile) and other architectures get
// the baseline loop only.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(CORDEM_NO_VECTOR_CLONES)
#define CORDEM_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define CORDEM_VECTOR_CLONES
#endif
