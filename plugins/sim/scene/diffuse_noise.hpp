// Noise of a diffuse (isotropic) sound field at an array of microphones, by Habets and Gannot's
// method ("Generating sensor signals in isotropic noise fields", JASA 122(6), 2007): independent
// white noises, one per microphone, are mixed frequency by frequency so that every pair of channels
// has the coherence of the field at their distance d,
//   spherical (sound from every direction in space):   Γ(ω) = sin(ωd/c) / (ωd/c)
//   cylindrical (every direction in the horizontal plane): Γ(ω) = J0(ωd/c).
// The mixing matrix at each frequency is V·Λ^½ from the eigendecomposition Γ = VΛVᵀ (Γ is only
// semi-definite at low frequencies, where every channel sees the same wave, so no Cholesky factor).
// The whole signal is one FFT frame, so the coherence is exact at every bin.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "scene/head.hpp"
#include "scene/random.hpp"

namespace percept::scene {

enum class DiffuseField { kSpherical, kCylindrical };
enum class NoiseSpectrum { kWhite, kPink };

// `samples` per microphone, mean power 1 over the channels, no DC.
std::vector<std::vector<float>> diffuse_noise(std::span<const Vec3> mics, std::size_t samples, int sample_rate, double speed_of_sound,
                                              DiffuseField field, NoiseSpectrum spectrum, Rng& rng);

// The field's coherence between two microphones `distance` m apart at `frequency` Hz.
double diffuse_coherence(DiffuseField field, double frequency, double distance, double speed_of_sound);

// Eigendecomposition of a symmetric n×n matrix (row-major) by cyclic Jacobi rotations: `a` becomes
// diagonal (the eigenvalues), `v` (n×n, row-major) holds the eigenvectors as columns.
void symmetric_eigen(std::vector<double>& a, std::vector<double>& v, std::size_t n);

}  // namespace percept::scene
