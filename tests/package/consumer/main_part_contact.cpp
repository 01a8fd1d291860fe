// A downstream program on deltaarray::simbody's libccd: two boxes pressed 1 mm into each other
// meet in one part-to-part contact (deltaarray/simbody/part_contact.hpp, linked to libccd by
// the package).
#include <deltaarray/simbody/part_contact.hpp>

#include <cstdio>
#include <vector>

int main() {
  using namespace deltaarray;
  const ObjectSpec box = ObjectSpec::cuboid(0.1, 0.1, 0.01, 0.1);
  const simbody::PartContacts contacts({box, box}, ContactModel{});
  std::vector<simbody::PartPose> poses(2);
  poses[1].origin = Vec3(0.099, 0.0, 0.0);
  simbody::PartContactResult out = contacts.makeResult();
  contacts.evaluate(poses, std::vector<simbody::PartVelocity>(2), out);
  std::printf("consumer_part_contact: %zu contact(s), depth %g m\n", out.contacts.size(),
              out.contacts.empty() ? 0.0 : out.contacts[0].depth);
  return out.contacts.size() == 1 ? 0 : 1;
}
