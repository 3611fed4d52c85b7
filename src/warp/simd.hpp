#pragma once
// SSE2 arithmetic on float triples (SSE2 is the x86-64 baseline: no -march flag needed).
//
// A glm::vec3 is loaded with one unaligned 16-byte load: its x, y, z, and in lane 3 whatever float
// follows it. Arrays read that way end with one spare vec3, so the last element's load stays in
// bounds. Lane 3 never reaches a stored or compared result: stores write x, y, z only, tests look at
// the low three lanes, horizontal sums add x, y, z.
//
// Every operation here is one IEEE operation per lane, in the order the scalar glm code it replaces
// uses ((x + y) + z for a dot product, u.y * v.z - u.z * v.y for a cross product), so a result does
// not depend on which loop computed it.
#include <glm/vec3.hpp>

#if !defined(__SSE2__)
#error "crumple_warp needs SSE2 (x86-64)"
#endif
#include <emmintrin.h>

#include <cstdint>

namespace crumple::warp::detail {

// A float triple stored in 16 aligned bytes with lane 3 zero (face normals), so that summing them
// is one aligned load and one add each.
struct alignas(16) Float4 {
  float x = 0.0f, y = 0.0f, z = 0.0f, w = 0.0f;
};

inline __m128 load3(const glm::vec3& v) { return _mm_loadu_ps(&v.x); }
inline __m128 load(const Float4& v) { return _mm_load_ps(&v.x); }
inline __m128 splat(float f) { return _mm_set1_ps(f); }
inline __m128 vector3(const glm::vec3& v) { return _mm_setr_ps(v.x, v.y, v.z, 0.0f); }

inline void store(Float4& out, __m128 v) { _mm_store_ps(&out.x, v); }
inline void store3(glm::vec3& out, __m128 v) {
  _mm_storel_pi(reinterpret_cast<__m64*>(&out.x), v);
  _mm_store_ss(&out.z, _mm_movehl_ps(v, v));
}
inline glm::vec3 toVec3(__m128 v) {
  glm::vec3 out;
  store3(out, v);
  return out;
}

inline __m128 zeroLane3(__m128 v) {
  return _mm_and_ps(v, _mm_castsi128_ps(_mm_setr_epi32(-1, -1, -1, 0)));
}
inline __m128 abs(__m128 v) { return _mm_and_ps(v, _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff))); }

// Bit i set when lane i of a comparison holds, for lanes x, y, z.
inline int lanes3(__m128 comparison) { return _mm_movemask_ps(comparison) & 7; }
// Float ==, as glm's operator== on vec3 (-0 == +0, NaN differs from everything).
inline bool equal3(__m128 a, __m128 b) { return lanes3(_mm_cmpneq_ps(a, b)) == 0; }

inline float sum3(__m128 v) {
  return _mm_cvtss_f32(_mm_add_ss(_mm_add_ss(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(1, 1, 1, 1))), _mm_movehl_ps(v, v)));
}
inline float length2(__m128 v) { return sum3(_mm_mul_ps(v, v)); }
// x * y * z, as (x * y) * z.
inline float product3(__m128 v) {
  return _mm_cvtss_f32(_mm_mul_ss(_mm_mul_ss(v, _mm_shuffle_ps(v, v, _MM_SHUFFLE(1, 1, 1, 1))), _mm_movehl_ps(v, v)));
}

// u x v with three shuffles: w = u * v.yzx - u.yzx * v holds (z, x, y) of the cross product, so
// w.yzx is the cross product; lane x is u.y * v.z - u.z * v.y, as glm::cross. Lane 3 comes out zero.
inline __m128 cross(__m128 u, __m128 v) {
  const __m128 uYzx = _mm_shuffle_ps(u, u, _MM_SHUFFLE(3, 0, 2, 1));
  const __m128 vYzx = _mm_shuffle_ps(v, v, _MM_SHUFFLE(3, 0, 2, 1));
  const __m128 w = _mm_sub_ps(_mm_mul_ps(u, vYzx), _mm_mul_ps(uYzx, v));
  return zeroLane3(_mm_shuffle_ps(w, w, _MM_SHUFFLE(3, 0, 2, 1)));
}

}  // namespace crumple::warp::detail
