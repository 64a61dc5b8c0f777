#pragma once
// Generalised advantage estimation (Schulman et al. 2016) over a [T, N] rollout, time-major.
//
//   delta_t = r_t + gamma^k_t * V(s_{t+1}) * (1 - done_t) - V(s_t)
//   A_t     = delta_t + gamma^k_t * lambda * (1 - done_t) * A_{t+1}
//   R_t     = A_t + V(s_t)                         (the value target)
//
// k_t is the number of moves transition t took: 1 with move actions, a goal decision's moves with goal
// actions (a semi-Markov step: gamma discounts per move, lambda per decision). Discounting a decision by
// one gamma whatever its length would make the rest of the episode worth more after a long decision than
// after a short one, so PPO would prefer long decisions for their length alone (docs/RESULTS.md, "The
// discount per move"). The rewards inside one decision are summed undiscounted (r_t).
//
// done_t = 1 means the episode ended with step t (target reached or step limit), so nothing is
// bootstrapped across it; V(s_T) for the step after the rollout is `bootstrap_values`. Episodes cut by
// the step limit are treated as terminal, as CleanRL does: the state carries no clock, and 400 steps is
// the task's own failure criterion.
#include <cstdint>
#include <span>

namespace surveyor::rl {

struct GaeParams {
  float gamma = 0.99F;
  float lambda = 0.95F;
};

// All spans are [T * N] (index t * N + n) except bootstrap_values [N]; `moves` may also be empty: one move
// per transition. Throws std::invalid_argument on a size mismatch or a transition of 0 moves.
void compute_gae(std::span<const float> rewards, std::span<const float> values, std::span<const float> dones,
                 std::span<const std::uint16_t> moves, std::span<const float> bootstrap_values, int num_steps,
                 int num_envs, const GaeParams& params, std::span<float> advantages, std::span<float> returns);

}  // namespace surveyor::rl
