#pragma once
// The tool frame of a generated model (frame kToolFrame of its transforms) and its geometric
// Jacobian, evaluated into a fixed workspace: what the task-space laws, the IK and the contact
// model need every cycle, without allocation. In math/ because control/ and plant/ both use it
// and neither may include the other.

#include <array>
#include <cstddef>

namespace runtime::math {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // row-major

// Tool position, rotation and Jacobian of a generated model, in a fixed workspace.
template <class Model>
class ToolKinematics {
 public:
  static constexpr int kDof = Model::kDof;
  static constexpr std::size_t kN = static_cast<std::size_t>(kDof);
  using Params = typename Model::Params;

  // Forward kinematics: the tool frame is frame kToolFrame of transforms() (named frames follow it).
  void pose(const double* q, const Params& p, Vec3& pos, Mat3* R = nullptr) noexcept {
    Model::transforms(q, T_.data(), p);
    const double* t = T_.data() + 16 * Model::kToolFrame;
    pos = {t[3], t[7], t[11]};
    if (R) *R = {t[0], t[1], t[2], t[4], t[5], t[6], t[8], t[9], t[10]};
  }
  Vec3 position(const double* q, const Params& p) noexcept {
    Vec3 pos;
    pose(q, p, pos);
    return pos;
  }
  // 6 × kDof geometric Jacobian (v; ω), base axes.
  const std::array<double, 6 * kN>& jacobian(const double* q, const Params& p) noexcept {
    Model::jacobian(q, J_.data(), p);
    return J_;
  }

 private:
  std::array<double, 16 * static_cast<std::size_t>(Model::kFrames)> T_{};
  std::array<double, 6 * kN> J_{};
};

}  // namespace runtime::math
