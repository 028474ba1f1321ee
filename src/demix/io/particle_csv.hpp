// Particle files: CSV with the header id,radius,x,y,z,vx,vy,vz,wx,wy,wz (SI
// units: m, m/s, rad/s). Read for initial states, written for
// particles_initial.csv, particles_final.csv and snapshots, sorted by id, with
// 17 significant digits so that a written state reads back exactly.
#pragma once

#include <istream>
#include <string>

#include "demix/particles/particles.hpp"

namespace demix {

inline constexpr const char* kParticleCsvHeader = "id,radius,x,y,z,vx,vy,vz,wx,wy,wz";

/// Reads a particle file; masses follow from `density` (kg/m^3). Errors
/// (InputError) name the file, the line and the field: missing fields,
/// non-numbers, NaN or infinity, radius <= 0, duplicate ids.
Particles read_particle_csv(const std::string& path, double density);

/// The same from a stream; `name` stands for the file in messages.
Particles read_particle_csv(std::istream& in, const std::string& name, double density);

/// The CSV text of the particles, rows sorted by id.
std::string particle_csv(const Particles& p);

/// Writes particle_csv(p) to path atomically.
void write_particle_csv(const std::string& path, const Particles& p);

}  // namespace demix
