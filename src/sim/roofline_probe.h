#pragma once
// What Bullet itself costs on this machine, for the roofline report (benchmarks/roofline.cc):
// the floor under formsim's physics and ray stages. Bullet types stay inside src/sim.
namespace formsim::sim {

struct BulletLimits {
  // One 240 Hz step of free boxes resting on the floor plane (no joints), 10 solver iterations,
  // per body: integration, AABBs, broadphase, one box-plane manifold and its solver rows.
  double us_per_body_step = 0.0;
  // One rayTestSingle (subsimplex convex cast) of a ray through a 0.4 m box.
  double ns_per_ray_box_hit = 0.0;
  // ... of a ray passing 0.1 m beside it (the cast has to prove the miss).
  double ns_per_ray_box_miss = 0.0;
};

// Medians of a few timed rounds (wall clock, single thread).
BulletLimits measure_bullet_limits(int bodies = 64);

}  // namespace formsim::sim
