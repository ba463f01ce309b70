/* The C side of mecanum-ffi's tests: loads the paper's gains from gains.json text, replays
 * the paper's circle's first second from the fixture written by the Rust step
 * (tests/fixtures/paper-circle-replay.txt, the floats' bits in hex) and checks that the
 * torques are the Rust step's bit for bit, in double precision (with and without the
 * feed-forward) and in single precision; then that bad input (a null pointer, malformed JSON,
 * a wrong wheel order, an unknown enum value) gives a status code and a message, and a few
 * kinematics and odometry calls.
 *
 * Build and run (ci.sh does): cc -std=c11 -I include tests/c/replay.c libmecanum_ffi.a
 * -lm -lpthread -ldl -o replay && ./replay tests/fixtures */

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mecanum.h"

static int failures = 0;

#define CHECK(cond, ...)                                                                   \
    do {                                                                                   \
        if (!(cond)) {                                                                     \
            fprintf(stderr, "FAILED %s:%d: %s: ", __FILE__, __LINE__, #cond);              \
            fprintf(stderr, __VA_ARGS__);                                                  \
            fprintf(stderr, "\n");                                                         \
            failures++;                                                                    \
        }                                                                                  \
    } while (0)

static char *read_file(const char *dir, const char *name) {
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *file = fopen(path, "rb");
    if (!file) {
        fprintf(stderr, "cannot open %s\n", path);
        exit(2);
    }
    fseek(file, 0, SEEK_END);
    long size = ftell(file);
    fseek(file, 0, SEEK_SET);
    char *text = malloc((size_t)size + 1);
    if (!text || fread(text, 1, (size_t)size, file) != (size_t)size) {
        fprintf(stderr, "cannot read %s\n", path);
        exit(2);
    }
    text[size] = '\0';
    fclose(file);
    return text;
}

static double f64_of(const char *word) {
    uint64_t bits = strtoull(word, NULL, 16);
    double x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

static float f32_of(const char *word) {
    uint32_t bits = (uint32_t)strtoul(word, NULL, 16);
    float x;
    memcpy(&x, &bits, sizeof x);
    return x;
}

static MecanumController *load(const char *json) {
    MecanumController *controller = NULL;
    MecanumStatus status = mecanum_controller_from_json(json, &controller);
    CHECK(status == MECANUM_STATUS_OK, "status %d: %s", (int)status, mecanum_last_error());
    return controller;
}

/* Replays every row; returns the number of rows. */
static int replay(const char *dir) {
    char *gains = read_file(dir, "paper-circle-gains.json");
    char *gains_ff = read_file(dir, "paper-circle-ff-gains.json");
    char *rows = read_file(dir, "paper-circle-replay.txt");
    MecanumController *plain = load(gains);
    MecanumController *ff = load(gains_ff);
    MecanumControllerF32 *single = NULL;
    CHECK(mecanum_controller_to_f32(plain, &single) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
    MecanumControllerF32 *refused = NULL;
    CHECK(mecanum_controller_to_f32(ff, &refused) == MECANUM_STATUS_FEEDFORWARD_NEEDS_F64,
          "the feed-forward gains have no f32 step");
    CHECK(refused == NULL, "nothing written on failure");
    CHECK(strstr(mecanum_last_error(), "feed-forward") != NULL, "%s", mecanum_last_error());

    int count = 0;
    for (char *line = strtok(rows, "\n"); line; line = strtok(NULL, "\n")) {
        if (line[0] == '#') continue;
        double x[31];
        float t32[4];
        char *cursor = line;
        for (int i = 0; i < 35; i++) {
            char *word = cursor;
            char *space = strchr(cursor, ' ');
            if (space) {
                *space = '\0';
                cursor = space + 1;
            }
            if (i < 31) x[i] = f64_of(word);
            else t32[i - 31] = f32_of(word);
        }
        double tau[4];
        CHECK(mecanum_controller_torques(plain, x + 1, x + 4, x + 7, x + 11, x + 14, x + 17, tau) ==
                  MECANUM_STATUS_OK,
              "%s", mecanum_last_error());
        CHECK(memcmp(tau, x + 23, sizeof tau) == 0, "row %d: tau %.17g vs %.17g", count, tau[0], x[23]);
        CHECK(mecanum_controller_torques(ff, x + 1, x + 4, x + 7, x + 11, x + 14, x + 17, tau) ==
                  MECANUM_STATUS_OK,
              "%s", mecanum_last_error());
        CHECK(memcmp(tau, x + 27, sizeof tau) == 0, "row %d: tau_ff %.17g vs %.17g", count, tau[0], x[27]);
        float in32[23], tau32[4];
        for (int i = 0; i < 23; i++) in32[i] = (float)x[i];
        CHECK(mecanum_controller_f32_torques(single, in32 + 1, in32 + 7, in32 + 11, in32 + 14, tau32) ==
                  MECANUM_STATUS_OK,
              "%s", mecanum_last_error());
        CHECK(memcmp(tau32, t32, sizeof tau32) == 0, "row %d: tau_f32 %.9g vs %.9g", count, tau32[0], t32[0]);
        count++;
    }
    mecanum_controller_f32_free(single);
    mecanum_controller_free(plain);
    mecanum_controller_free(ff);
    free(gains);
    free(gains_ff);
    free(rows);
    return count;
}

static void bad_input(const char *dir) {
    double v3[3] = {0}, v4[4] = {0}, tau[4];
    MecanumController *controller = NULL;

    /* A null pointer. */
    CHECK(mecanum_controller_from_json(NULL, &controller) == MECANUM_STATUS_NULL_POINTER, "null json");
    CHECK(strstr(mecanum_last_error(), "`json`") != NULL, "%s", mecanum_last_error());
    CHECK(mecanum_controller_torques(NULL, v3, v3, v4, v3, v3, v3, tau) == MECANUM_STATUS_NULL_POINTER,
          "null controller");
    CHECK(strstr(mecanum_last_error(), "`controller`") != NULL, "%s", mecanum_last_error());

    /* Malformed JSON. */
    CHECK(mecanum_controller_from_json("{\"format\": ", &controller) == MECANUM_STATUS_INVALID_GAINS,
          "malformed");
    CHECK(strstr(mecanum_last_error(), "not valid JSON") != NULL, "%s", mecanum_last_error());
    CHECK(controller == NULL, "nothing written on failure");

    /* A wrong wheel order: the real file with RL and RR swapped. */
    char *gains = read_file(dir, "paper-circle-gains.json");
    char *order = strstr(gains, "\"wheel_order\"");
    CHECK(order != NULL, "the file has a wheel order");
    if (order) {
        char *rl = strstr(order, "\"RL\"");
        char *rr = strstr(order, "\"RR\"");
        memcpy(rl + 1, "RR", 2);
        memcpy(rr + 1, "RL", 2);
    }
    CHECK(mecanum_controller_from_json(gains, &controller) == MECANUM_STATUS_INVALID_GAINS, "order");
    CHECK(strstr(mecanum_last_error(), "wheel_order") != NULL, "%s", mecanum_last_error());
    free(gains);

    /* A non-finite input and an unknown enum value. */
    MecanumRobotParams params;
    CHECK(mecanum_robot_params_paper(&params) == MECANUM_STATUS_OK, "paper");
    double twist[3] = {0.1, NAN, 0.0};
    CHECK(mecanum_wheel_speeds(&params, twist, NULL, v4) == MECANUM_STATUS_INVALID_ARGUMENT, "nan");
    CHECK(strstr(mecanum_last_error(), "twist[1]") != NULL, "%s", mecanum_last_error());
    CHECK(mecanum_wheel_speed_limit(v4, 10.0, 7, v4) == MECANUM_STATUS_INVALID_ARGUMENT, "enum");
    CHECK(strstr(mecanum_last_error(), "desaturate") != NULL, "%s", mecanum_last_error());
    params.wheel_radius = -1.0;
    MecanumOdometry *odometry = NULL;
    CHECK(mecanum_odometry_new(&params, v3, &odometry) == MECANUM_STATUS_INVALID_ARGUMENT, "radius");
    CHECK(strstr(mecanum_last_error(), "wheel_radius") != NULL, "%s", mecanum_last_error());
}

static void kinematics_and_odometry(void) {
    /* WPILib's MecanumDriveKinematicsTest robot: a = b = 12, r = 1; about the front-left
     * wheel (12, 12), (5, 2, 1) gives 3, 31, -17, 51 (exact in doubles). */
    MecanumRobotParams params;
    mecanum_robot_params_paper(&params);
    params.half_length = 12.0;
    params.half_width = 12.0;
    params.wheel_radius = 1.0;
    double twist[3] = {5.0, 2.0, 1.0}, center[2] = {12.0, 12.0}, speeds[4];
    CHECK(mecanum_wheel_speeds(&params, twist, center, speeds) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
    CHECK(speeds[0] == 3.0 && speeds[1] == 31.0 && speeds[2] == -17.0 && speeds[3] == 51.0,
          "%g %g %g %g", speeds[0], speeds[1], speeds[2], speeds[3]);

    /* Odometry: four wheels one turn forward on the paper's robot, 2 pi r ahead. */
    mecanum_robot_params_paper(&params);
    double start[3] = {0.0, 0.0, 0.0}, angles[4] = {0.0, 0.0, 0.0, 0.0}, pose[3];
    MecanumOdometry *odometry = NULL;
    CHECK(mecanum_odometry_new(&params, start, &odometry) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
    mecanum_odometry_update_angles(odometry, angles, pose);
    for (int i = 0; i < 4; i++) angles[i] = 2.0 * M_PI;
    CHECK(mecanum_odometry_update_angles(odometry, angles, pose) == MECANUM_STATUS_OK, "update");
    CHECK(fabs(pose[0] - 2.0 * M_PI * 0.05) < 1e-15 && pose[1] == 0.0 && pose[2] == 0.0, "%g %g %g",
          pose[0], pose[1], pose[2]);
    mecanum_odometry_free(odometry);

    /* The wheel-speed limit, scale mode: WPILib's desaturate vector (5, 6, 4, 7) to 5.5. */
    double wheel[4] = {5.0, 6.0, 4.0, 7.0}, limited[4];
    CHECK(mecanum_wheel_speed_limit(wheel, 5.5, MECANUM_DESATURATE_SCALE, limited) == MECANUM_STATUS_OK, "limit");
    CHECK(fabs(limited[3] - 5.5) < 1e-15 && fabs(limited[0] - 5.0 * 5.5 / 7.0) < 1e-15, "%g", limited[0]);
}

int main(int argc, char **argv) {
    const char *dir = argc > 1 ? argv[1] : "tests/fixtures";
    int rows = replay(dir);
    CHECK(rows == 101, "%d rows", rows);
    bad_input(dir);
    kinematics_and_odometry();
    printf("mecanum-ffi C test (library %s): %d rows replayed bit for bit\n", mecanum_version(), rows);
    printf("%d passed, %d failed\n", failures == 0 ? 1 : 0, failures);
    return failures == 0 ? 0 : 1;
}
