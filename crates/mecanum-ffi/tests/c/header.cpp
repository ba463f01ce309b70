// mecanum.h from C++ (a ros2_control plugin's language): the header compiles as C++17 with
// every warning an error, and the functions link and answer. Built and run by ci.sh.

#include <cstdio>
#include <cstring>

#include "mecanum.h"

int main() {
    int failures = 0;
    MecanumRobotParams params{};
    if (mecanum_robot_params_paper(&params) != MECANUM_STATUS_OK || params.wheel_radius != 0.05) {
        std::fprintf(stderr, "FAILED: the paper's parameters\n");
        failures++;
    }
    double twist[3] = {0.4, 0.0, 0.0};
    double speeds[4] = {0.0, 0.0, 0.0, 0.0};
    if (mecanum_wheel_speeds(&params, twist, nullptr, speeds) != MECANUM_STATUS_OK || speeds[0] != 8.0) {
        std::fprintf(stderr, "FAILED: wheel speeds %g\n", speeds[0]);
        failures++;
    }
    double tau[4];
    MecanumStatus status =
        mecanum_controller_torques(nullptr, twist, twist, speeds, twist, twist, twist, tau);
    if (status != MECANUM_STATUS_NULL_POINTER ||
        std::strstr(mecanum_last_error(), "`controller` is a null pointer") == nullptr) {
        std::fprintf(stderr, "FAILED: status %d, message %s\n", static_cast<int>(status),
                     mecanum_last_error());
        failures++;
    }
    std::printf("mecanum-ffi C++ test: %d failed\n", failures);
    return failures == 0 ? 0 : 1;
}
