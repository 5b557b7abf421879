#pragma once
// DISC_HD marks the functions compiled for both back ends: host, and CUDA device under nvcc.
#if defined(__CUDACC__)
#  define DISC_HD __host__ __device__
#else
#  define DISC_HD
#endif
