/* The C side of mecanum-ffi's tests, through include/mecanum.h only. It
 * 1. loads the paper's gains from gains.json text and from arrays
 *    (tests/fixtures/paper-circle-gains.json, paper-circle-gains-arrays.txt) and checks that
 *    both hold the same gains;
 * 2. replays the paper's circle's first second from the fixture written by the Rust step
 *    (tests/fixtures/paper-circle-replay.txt, the floats' bits in hex; layout in
 *    tests/fixtures/README.md) and checks that the torques are the Rust step's bit for bit in
 *    double precision (gains from JSON, from arrays, with the feed-forward, with a wheel-speed
 *    limit) and in single precision (without and with the limit), and the odometry's poses
 *    (without and with a gyro, and in single precision) too;
 * 3. checks bad input: a null pointer, malformed JSON, a wrong wheel order, a non-finite
 *    number, an unknown enum value and an invalid robot parameter each give a status code and
 *    a message, and write nothing;
 * 4. checks the kinematics on WPILib's MecanumDriveKinematicsTest vectors, the odometry and the
 *    wheel-speed limit on cases with known answers.
 *
 * Build and run (ci.sh does, with the link line of docs/embedding.md):
 *   cc -std=c11 -I include tests/c/replay.c libmecanum_ffi.a -lgcc_s -lutil -lrt -lpthread \
 *      -lm -ldl -lc -o replay && ./replay tests/fixtures
 * Exit status 0 when every check passes, 1 otherwise, 2 when a fixture file cannot be read. */

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mecanum.h"

static int checks = 0;
static int failures = 0;

#define CHECK(cond, ...)                                                                   \
    do {                                                                                   \
        checks++;                                                                          \
        if (!(cond)) {                                                                     \
            fprintf(stderr, "FAILED %s:%d: %s: ", __FILE__, __LINE__, #cond);              \
            fprintf(stderr, __VA_ARGS__);                                                  \
            fprintf(stderr, "\n");                                                         \
            failures++;                                                                    \
        }                                                                                  \
    } while (0)

/* A status and a message containing `word`. */
#define CHECK_REFUSED(call, status, word)                                                  \
    do {                                                                                   \
        MecanumStatus got_ = (call);                                                       \
        CHECK(got_ == (status), "status %d, expected %d: %s", (int)got_, (int)(status),    \
              mecanum_last_error());                                                       \
        CHECK(strstr(mecanum_last_error(), (word)) != NULL, "%s not in \"%s\"", (word),    \
              mecanum_last_error());                                                       \
    } while (0)

/* The replay file's layout (tests/fixtures/README.md): 43 doubles, then 11 floats. */
enum {
    T = 0,
    Q = 1,
    Q_DOT = 4,
    WHEEL_SPEEDS = 7,
    POSE_D = 11,
    VELOCITY_D = 14,
    ACCELERATION_D = 17,
    TAU = 20,
    TAU_FF = 24,
    TAU_LIMITED = 28,
    PHI = 32,
    ODOMETRY = 36,
    ODOMETRY_GYRO = 39,
    GYRO = 42,
    F64_WORDS = 43,
    TAU_F32 = 0,
    TAU_F32_LIMITED = 4,
    ODOMETRY_F32 = 8,
    F32_WORDS = 11,
    ROWS = 101
};

/* The wheel-speed limit of the fixture's limited columns (tests/common/mod.rs `LIMIT`). */
static const double LIMIT = 6.0;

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

/* Reads `n` hex doubles after "key " on its line of `text` into `out`; returns how many. */
static int read_array(const char *text, const char *key, double *out, int n) {
    size_t len = strlen(key);
    for (const char *line = text; line && *line; line = strchr(line, '\n') ? strchr(line, '\n') + 1 : NULL) {
        if (strncmp(line, key, len) == 0 && line[len] == ' ') {
            const char *cursor = line + len;
            int i = 0;
            for (; i < n; i++) {
                char *end;
                uint64_t bits = strtoull(cursor, &end, 16);
                if (end == cursor) break;
                memcpy(&out[i], &bits, sizeof bits);
                cursor = end;
            }
            return i;
        }
    }
    return 0;
}

static MecanumController *load_json(const char *json) {
    MecanumController *controller = NULL;
    MecanumStatus status = mecanum_controller_from_json(json, &controller);
    CHECK(status == MECANUM_STATUS_OK, "status %d: %s", (int)status, mecanum_last_error());
    return controller;
}

/* The controller of paper-circle-gains-arrays.txt, and a check that its gains are `json`'s. */
static MecanumController *load_arrays(const char *dir, const MecanumController *json) {
    char *text = read_file(dir, "paper-circle-gains-arrays.txt");
    double k[16], v[16], kp[3], period[1], p[12], ff[1] = {0.0};
    CHECK(read_array(text, "k", k, 16) == 16, "k");
    CHECK(read_array(text, "v", v, 16) == 16, "v");
    CHECK(read_array(text, "kinematic_gain", kp, 3) == 3, "kinematic_gain");
    CHECK(read_array(text, "sample_period", period, 1) == 1, "sample_period");
    CHECK(read_array(text, "design_model", p, 12) == 12, "design_model");
    const char *feedforward = strstr(text, "\nfeedforward ");
    const char *model = strstr(text, "\nmodel ");
    CHECK(feedforward && model, "feedforward and model lines");
    ff[0] = feedforward ? atof(feedforward + 13) : 0.0;
    MecanumRobotParams params = {
        .platform_mass = p[0],
        .wheel_mass = p[1],
        .platform_inertia = p[2],
        .wheel_inertia = p[3],
        .wheel_radius = p[4],
        .half_length = p[5],
        .half_width = p[6],
        .mass_center_offset = {p[7], p[8]},
        .friction_coefficient = p[9],
        .gravity = p[10],
        .friction_smoothing = p[11],
        .model = model ? (uint32_t)atoi(model + 7) : 99,
    };
    MecanumController *controller = NULL;
    MecanumStatus status =
        mecanum_controller_from_arrays(k, v, kp, ff[0] != 0.0, &params, period[0], &controller);
    CHECK(status == MECANUM_STATUS_OK, "status %d: %s", (int)status, mecanum_last_error());

    /* The JSON controller holds the same gains and design model, bit for bit. */
    double jk[16], jv[16], jkp[3], jperiod = -1.0;
    bool jff = true;
    MecanumRobotParams jparams;
    CHECK(mecanum_controller_gains(json, jk, jv, jkp) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
    CHECK(mecanum_controller_info(json, &jff, &jperiod, &jparams) == MECANUM_STATUS_OK, "%s",
          mecanum_last_error());
    CHECK(memcmp(jk, k, sizeof k) == 0 && memcmp(jv, v, sizeof v) == 0 && memcmp(jkp, kp, sizeof kp) == 0,
          "gains from JSON and from arrays differ");
    CHECK(!jff && jperiod == 0.0, "feedforward %d, sample period %g", (int)jff, jperiod);
    CHECK(jparams.wheel_radius == params.wheel_radius && jparams.half_length == params.half_length &&
              jparams.platform_mass == params.platform_mass && jparams.model == params.model,
          "design models differ");
    free(text);
    return controller;
}

static void torques(const MecanumController *c, const double *x, double tau[4]) {
    MecanumStatus status = mecanum_controller_torques(c, x + Q, x + Q_DOT, x + WHEEL_SPEEDS, x + POSE_D,
                                                      x + VELOCITY_D, x + ACCELERATION_D, tau);
    CHECK(status == MECANUM_STATUS_OK, "%s", mecanum_last_error());
}

static void torques_f32(const MecanumControllerF32 *c, const float *x, float tau[4]) {
    MecanumStatus status = mecanum_controller_f32_torques(c, x + Q, x + WHEEL_SPEEDS, x + POSE_D, x + VELOCITY_D, tau);
    CHECK(status == MECANUM_STATUS_OK, "%s", mecanum_last_error());
}

/* Replays every row; returns the number of rows. */
static int replay(const char *dir) {
    char *gains = read_file(dir, "paper-circle-gains.json");
    char *gains_ff = read_file(dir, "paper-circle-ff-gains.json");
    char *rows = read_file(dir, "paper-circle-replay.txt");
    MecanumController *json = load_json(gains);
    MecanumController *arrays = load_arrays(dir, json);
    MecanumController *ff = load_json(gains_ff);
    MecanumController *limited = load_json(gains);
    CHECK(mecanum_controller_set_wheel_speed_limit(limited, LIMIT, MECANUM_DESATURATE_SCALE) == MECANUM_STATUS_OK,
          "%s", mecanum_last_error());
    MecanumControllerF32 *single = NULL, *single_limited = NULL, *refused = NULL;
    CHECK(mecanum_controller_to_f32(json, &single) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
    CHECK(mecanum_controller_to_f32(limited, &single_limited) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
    CHECK_REFUSED(mecanum_controller_to_f32(ff, &refused), MECANUM_STATUS_FEEDFORWARD_NEEDS_F64, "feed-forward");
    CHECK(refused == NULL, "nothing written on failure");

    MecanumRobotParams params;
    CHECK(mecanum_robot_params_paper(&params) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
    MecanumOdometry *wheels = NULL, *gyro = NULL;
    MecanumOdometryF32 *wheels32 = NULL;

    int count = 0;
    for (char *line = strtok(rows, "\n"); line; line = strtok(NULL, "\n")) {
        if (line[0] == '#') continue;
        double x[F64_WORDS];
        float expected32[F32_WORDS];
        char *cursor = line;
        for (int i = 0; i < F64_WORDS + F32_WORDS; i++) {
            char *word = cursor;
            char *space = strchr(cursor, ' ');
            if (space) {
                *space = '\0';
                cursor = space + 1;
            }
            if (i < F64_WORDS) x[i] = f64_of(word);
            else expected32[i - F64_WORDS] = f32_of(word);
        }
        if (count == 0) {
            CHECK(mecanum_odometry_new(&params, x + Q, &wheels) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
            CHECK(mecanum_odometry_new(&params, x + Q, &gyro) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
            float start32[3] = {(float)x[Q], (float)x[Q + 1], (float)x[Q + 2]};
            CHECK(mecanum_odometry_f32_new(&params, start32, &wheels32) == MECANUM_STATUS_OK, "%s",
                  mecanum_last_error());
        }
        double tau[4];
        torques(json, x, tau);
        CHECK(memcmp(tau, x + TAU, sizeof tau) == 0, "row %d: tau %.17g vs %.17g", count, tau[0], x[TAU]);
        torques(arrays, x, tau);
        CHECK(memcmp(tau, x + TAU, sizeof tau) == 0, "row %d: tau (arrays) %.17g vs %.17g", count, tau[0], x[TAU]);
        torques(ff, x, tau);
        CHECK(memcmp(tau, x + TAU_FF, sizeof tau) == 0, "row %d: tau_ff %.17g vs %.17g", count, tau[0], x[TAU_FF]);
        torques(limited, x, tau);
        CHECK(memcmp(tau, x + TAU_LIMITED, sizeof tau) == 0, "row %d: tau_limited %.17g vs %.17g", count, tau[0],
              x[TAU_LIMITED]);

        /* Single precision: the inputs rounded to float, as the Rust side rounds them. */
        float x32[F64_WORDS], tau32[4];
        for (int i = 0; i < F64_WORDS; i++) x32[i] = (float)x[i];
        torques_f32(single, x32, tau32);
        CHECK(memcmp(tau32, expected32 + TAU_F32, sizeof tau32) == 0, "row %d: tau_f32 %.9g vs %.9g", count,
              (double)tau32[0], (double)expected32[TAU_F32]);
        torques_f32(single_limited, x32, tau32);
        CHECK(memcmp(tau32, expected32 + TAU_F32_LIMITED, sizeof tau32) == 0, "row %d: tau_f32_limited %.9g vs %.9g",
              count, (double)tau32[0], (double)expected32[TAU_F32_LIMITED]);

        double pose[3];
        CHECK(mecanum_odometry_update_angles(wheels, x + PHI, pose) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
        CHECK(memcmp(pose, x + ODOMETRY, sizeof pose) == 0, "row %d: odometry x %.17g vs %.17g", count, pose[0],
              x[ODOMETRY]);
        CHECK(mecanum_odometry_update_with_gyro(gyro, x[GYRO], x + PHI, pose) == MECANUM_STATUS_OK, "%s",
              mecanum_last_error());
        CHECK(memcmp(pose, x + ODOMETRY_GYRO, sizeof pose) == 0, "row %d: odometry (gyro) x %.17g vs %.17g", count,
              pose[0], x[ODOMETRY_GYRO]);
        float pose32[3];
        CHECK(mecanum_odometry_f32_update_angles(wheels32, x32 + PHI, pose32) == MECANUM_STATUS_OK, "%s",
              mecanum_last_error());
        CHECK(memcmp(pose32, expected32 + ODOMETRY_F32, sizeof pose32) == 0, "row %d: odometry (f32) x %.9g vs %.9g",
              count, (double)pose32[0], (double)expected32[ODOMETRY_F32]);
        count++;
    }
    mecanum_odometry_free(wheels);
    mecanum_odometry_free(gyro);
    mecanum_odometry_f32_free(wheels32);
    mecanum_controller_f32_free(single);
    mecanum_controller_f32_free(single_limited);
    mecanum_controller_free(json);
    mecanum_controller_free(arrays);
    mecanum_controller_free(ff);
    mecanum_controller_free(limited);
    free(gains);
    free(gains_ff);
    free(rows);
    return count;
}

static void bad_input(const char *dir) {
    double v3[3] = {0}, v4[4] = {0}, tau[4] = {7.0, 7.0, 7.0, 7.0};
    MecanumController *controller = NULL;
    char *text = read_file(dir, "paper-circle-gains.json");
    MecanumController *good = load_json(text);

    /* A null pointer: named in the message, nothing written. */
    CHECK_REFUSED(mecanum_controller_from_json(NULL, &controller), MECANUM_STATUS_NULL_POINTER,
                  "`json` is a null pointer");
    CHECK(controller == NULL, "nothing written on failure");
    CHECK_REFUSED(mecanum_controller_from_json(text, NULL), MECANUM_STATUS_NULL_POINTER, "`out`");
    CHECK_REFUSED(mecanum_controller_torques(NULL, v3, v3, v4, v3, v3, v3, tau), MECANUM_STATUS_NULL_POINTER,
                  "`controller` is a null pointer");
    CHECK_REFUSED(mecanum_controller_torques(good, v3, NULL, v4, v3, v3, v3, tau), MECANUM_STATUS_NULL_POINTER,
                  "`q_dot` is a null pointer");
    CHECK_REFUSED(mecanum_controller_torques(good, v3, v3, v4, v3, v3, v3, NULL), MECANUM_STATUS_NULL_POINTER,
                  "`tau` is a null pointer");
    CHECK(tau[0] == 7.0 && tau[3] == 7.0, "nothing written on failure");
    CHECK_REFUSED(mecanum_odometry_update_angles(NULL, v4, v3), MECANUM_STATUS_NULL_POINTER, "`odometry`");
    mecanum_controller_free(NULL); /* allowed, as free(NULL) is */

    /* Malformed JSON. */
    CHECK_REFUSED(mecanum_controller_from_json("{\"format\": ", &controller), MECANUM_STATUS_INVALID_GAINS,
                  "not valid JSON");
    CHECK(controller == NULL, "nothing written on failure");
    CHECK_REFUSED(mecanum_controller_from_json("", &controller), MECANUM_STATUS_INVALID_GAINS, "JSON object");

    /* A wrong wheel order: the real file with RL and RR swapped in `wheel_order`. */
    char *order = strstr(text, "\"wheel_order\"");
    CHECK(order != NULL, "the file has a wheel order");
    if (order) {
        char *rl = strstr(order, "\"RL\"");
        char *rr = strstr(order, "\"RR\"");
        CHECK(rl && rr && rl < rr, "RL before RR");
        if (rl && rr) {
            memcpy(rl + 1, "RR", 2);
            memcpy(rr + 1, "RL", 2);
        }
    }
    CHECK_REFUSED(mecanum_controller_from_json(text, &controller), MECANUM_STATUS_INVALID_GAINS, "`wheel_order`");
    CHECK(controller == NULL, "nothing written on failure");
    free(text);

    /* A non-finite input, an unknown enum value, an invalid robot parameter. */
    MecanumRobotParams params;
    CHECK(mecanum_robot_params_paper(&params) == MECANUM_STATUS_OK, "paper");
    double twist[3] = {0.1, NAN, 0.0};
    CHECK_REFUSED(mecanum_wheel_speeds(&params, twist, NULL, v4), MECANUM_STATUS_INVALID_ARGUMENT, "`twist[1]`");
    CHECK_REFUSED(mecanum_wheel_speed_limit(v4, 10.0, 7, v4), MECANUM_STATUS_INVALID_ARGUMENT, "`desaturate` = 7");
    CHECK_REFUSED(mecanum_controller_set_wheel_speed_limit(good, 0.0, MECANUM_DESATURATE_CLAMP),
                  MECANUM_STATUS_INVALID_ARGUMENT, "`max_speed`");
    params.wheel_radius = -1.0;
    MecanumOdometry *odometry = NULL;
    CHECK_REFUSED(mecanum_odometry_new(&params, v3, &odometry), MECANUM_STATUS_INVALID_ARGUMENT, "wheel_radius");
    CHECK(odometry == NULL, "nothing written on failure");
    mecanum_controller_free(good);
}

static void kinematics_and_odometry(void) {
    /* WPILib's MecanumDriveKinematicsTest robot: a = b = 12, r = 1; about the front-left
     * wheel (12, 12), rotation at 1 rad/s gives 0, 24, -24, 48 and (5, 2, 1) gives
     * 3, 31, -17, 51 (exact in doubles). */
    MecanumRobotParams params;
    mecanum_robot_params_paper(&params);
    params.half_length = 12.0;
    params.half_width = 12.0;
    params.wheel_radius = 1.0;
    double center[2] = {12.0, 12.0}, speeds[4];
    double spin[3] = {0.0, 0.0, 1.0};
    CHECK(mecanum_wheel_speeds(&params, spin, center, speeds) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
    CHECK(speeds[0] == 0.0 && speeds[1] == 24.0 && speeds[2] == -24.0 && speeds[3] == 48.0, "%g %g %g %g", speeds[0],
          speeds[1], speeds[2], speeds[3]);
    double twist[3] = {5.0, 2.0, 1.0};
    CHECK(mecanum_wheel_speeds(&params, twist, center, speeds) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
    CHECK(speeds[0] == 3.0 && speeds[1] == 31.0 && speeds[2] == -17.0 && speeds[3] == 51.0, "%g %g %g %g", speeds[0],
          speeds[1], speeds[2], speeds[3]);
    /* And back: the body twist at C of those wheel speeds, a rigid motion (no null space). */
    double body[3], null_space = 1.0;
    CHECK(mecanum_body_twist(&params, speeds, body, &null_space) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
    /* v_x, v_y and the null space are sums of exact quarters; w sums multiples of 1/96. */
    CHECK(body[0] == 17.0 && body[1] == -10.0 && fabs(body[2] - 1.0) < 1e-15 && null_space == 0.0, "%g %g %.17g %g",
          body[0], body[1], body[2], null_space);

    /* discretize: following the corrected twist for dt reaches (v_x dt, v_y dt, w dt); for
     * a twist without rotation it is the twist itself. */
    double straight[3] = {1.0, 0.5, 0.0}, corrected[3];
    CHECK(mecanum_discretize(straight, 0.02, corrected) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
    CHECK(corrected[0] == 1.0 && corrected[1] == 0.5 && corrected[2] == 0.0, "%g %g %g", corrected[0], corrected[1],
          corrected[2]);

    /* Odometry: four wheels one turn forward on the paper's robot, 2 pi r ahead. */
    mecanum_robot_params_paper(&params);
    double start[3] = {0.0, 0.0, 0.0}, angles[4] = {0.0, 0.0, 0.0, 0.0}, pose[3];
    MecanumOdometry *odometry = NULL;
    CHECK(mecanum_odometry_new(&params, start, &odometry) == MECANUM_STATUS_OK, "%s", mecanum_last_error());
    mecanum_odometry_update_angles(odometry, angles, pose);
    for (int i = 0; i < 4; i++) angles[i] = 2.0 * M_PI;
    CHECK(mecanum_odometry_update_angles(odometry, angles, pose) == MECANUM_STATUS_OK, "update");
    CHECK(fabs(pose[0] - 2.0 * M_PI * 0.05) < 1e-15 && pose[1] == 0.0 && pose[2] == 0.0, "%g %g %g", pose[0],
          pose[1], pose[2]);
    mecanum_odometry_free(odometry);

    /* The wheel-speed limit, scale mode: WPILib's desaturate vector (5, 6, 4, 7) to 5.5. */
    double wheel[4] = {5.0, 6.0, 4.0, 7.0}, limited[4];
    CHECK(mecanum_wheel_speed_limit(wheel, 5.5, MECANUM_DESATURATE_SCALE, limited) == MECANUM_STATUS_OK, "limit");
    CHECK(fabs(limited[3] - 5.5) < 1e-15 && fabs(limited[0] - 5.0 * 5.5 / 7.0) < 1e-15, "%g", limited[0]);
    float wheel32[4] = {5.0f, 6.0f, 4.0f, 7.0f}, limited32[4];
    CHECK(mecanum_wheel_speed_limit_f32(wheel32, 5.5f, MECANUM_DESATURATE_CLAMP, limited32) == MECANUM_STATUS_OK,
          "limit");
    CHECK(limited32[0] == 5.0f && limited32[1] == 5.5f && limited32[2] == 4.0f && limited32[3] == 5.5f, "%g",
          (double)limited32[1]);
}

int main(int argc, char **argv) {
    const char *dir = argc > 1 ? argv[1] : "tests/fixtures";
    int rows = replay(dir);
    CHECK(rows == ROWS, "%d rows", rows);
    bad_input(dir);
    kinematics_and_odometry();
    printf("mecanum-ffi C test (library %s): %d rows replayed bit for bit; %d checks, %d failed\n",
           mecanum_version(), rows, checks, failures);
    return failures == 0 ? 0 : 1;
}
