// Must not compile: NotARobot has a name but no kinematics. The build log must say what is
// missing (checked by the ctest kinematics.compile_fail.not_a_robot).
#include <deltaarray/kinematics/array_kinematics.hpp>

struct NotARobot {
  static constexpr const char* kName = "NotARobot";
};

int main() {
  deltaarray::ArrayKinematics<NotARobot>* array = nullptr;
  (void)sizeof(deltaarray::ArrayKinematics<NotARobot>);
  return array == nullptr ? 0 : 1;
}
