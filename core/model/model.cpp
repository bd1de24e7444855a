#include "core/model/model.hpp"

#include <algorithm>

namespace pronk::model {

int Model::frameIndex(std::string_view frame_name) const {
  const auto it = std::find_if(frames.begin(), frames.end(), [&](const Frame& f) { return f.name == frame_name; });
  return it == frames.end() ? -1 : static_cast<int>(it - frames.begin());
}

int Model::jointIndex(std::string_view joint_name) const {
  const auto it = std::find(joint_names.begin(), joint_names.end(), joint_name);
  return it == joint_names.end() ? -1 : static_cast<int>(it - joint_names.begin());
}

Eigen::VectorXd Model::neutralConfiguration() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq);
  q[6] = 1.0;
  return q;
}

}  // namespace pronk::model
