#include "bench/bench_models.hpp"

#include <sstream>

namespace dyson::bench {

std::string seven_link_urdf() {
  std::ostringstream urdf;
  urdf << "<robot name='arm7'><link name='base'/>";
  for (int i = 1; i <= 7; ++i) {
    std::ostringstream parent;  // built by stream: GCC 12 warns falsely on "l" + to_string()
    if (i == 1)
      parent << "base";
    else
      parent << 'l' << i - 1;
    urdf << "<link name='l" << i << "'><inertial><origin xyz='0 0 0.15'/><mass value='1.5'/>"
         << "<inertia ixx='0.012' ixy='0' ixz='0' iyy='0.012' iyz='0' izz='0.002'/></inertial>"
         << "</link><joint name='j" << i << "' type='revolute'><parent link='" << parent.str()
         << "'/><child link='l" << i << "'/><origin xyz='0 0 " << (i == 1 ? 0.0 : 0.3)
         << "'/><axis xyz='0 " << (i % 2 ? "0 1" : "1 0")
         << "'/><limit lower='-3' upper='3' effort='50' velocity='5'/>"
         << "</joint>";
  }
  urdf << "</robot>";
  return urdf.str();
}

}  // namespace dyson::bench
