/* Bad input to the C ABI: each a documented status, no crash, no undefined behaviour (run
 * under -fsanitize=address,undefined by tests/c_abi.rs).
 * Usage: bad_input CONTROLLER_FILE OTHER_VERSION_FILE FILTERED_FILE GUIDED_FILE ENVELOPE_FILE
 *        FIVE_STATES_FILE
 * ENVELOPE_FILE: design_autopilot(depth=ENVELOPE_DEPTH_DESIGN): the depth channel on the
 * diving block with heave (w, q, theta, z), the heading channel (v, r, psi) beside it padded
 * to 4 states with the surge u (state 0, a zero coefficient).
 * FIVE_STATES_FILE: CONTROLLER_FILE with its channel size field set to 5 (checksum mended).
 * OTHER_VERSION_FILE: CONTROLLER_FILE marked version 2 (before the guidance block).
 * GUIDED_FILE: the REMUS 100 lawnmower's autopilot with its guidance (heading channel 0,
 * depth channel 1).
 * FILTERED_FILE: two channels, each with a steady Kalman filter on three instruments
 * (instrument 0 due at sample 0 of 10, 1 at every sample, 2 at samples 0, 3, 5, 8) and a
 * speed schedule. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "frsmc_law.h"

static int failures = 0;

#define EXPECT(cond)                                                             \
    do {                                                                         \
        if (!(cond)) {                                                           \
            fprintf(stderr, "%s:%d: expected %s\n", __FILE__, __LINE__, #cond); \
            failures++;                                                          \
        }                                                                        \
    } while (0)

static unsigned char *read_file(const char *path, size_t *len) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        perror(path);
        exit(2);
    }
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = malloc((size_t)n);
    if (!b || fread(b, 1, (size_t)n, f) != (size_t)n) {
        fprintf(stderr, "cannot read %s\n", path);
        exit(2);
    }
    fclose(f);
    *len = (size_t)n;
    return b;
}

int main(int argc, char **argv) {
    if (argc != 7) {
        fprintf(stderr,
                "usage: %s CONTROLLER_FILE OTHER_VERSION_FILE FILTERED_FILE GUIDED_FILE ENVELOPE_FILE "
                "FIVE_STATES_FILE\n",
                argv[0]);
        return 2;
    }
    size_t len, other_len, filtered_len;
    unsigned char *bytes = read_file(argv[1], &len);
    unsigned char *other = read_file(argv[2], &other_len);
    unsigned char *filtered = read_file(argv[3], &filtered_len);
    size_t guided_len, envelope_len, five_len;
    unsigned char *guided = read_file(argv[4], &guided_len);
    unsigned char *envelope = read_file(argv[5], &envelope_len);
    unsigned char *five = read_file(argv[6], &five_len);
    FrsmcLaw *law = NULL;

    /* null pointers */
    EXPECT(frsmc_law_create(NULL, len, &law) == FRSMC_LAW_STATUS_NULL_POINTER);
    EXPECT(frsmc_law_create(bytes, len, NULL) == FRSMC_LAW_STATUS_NULL_POINTER);
    EXPECT(law == NULL);

    /* every truncation: each a copy of exactly that many bytes, so that a read past it is
     * caught by the sanitizer */
    for (size_t n = 0; n < len; n++) {
        unsigned char *cut = malloc(n ? n : 1);
        memcpy(cut, bytes, n);
        FrsmcLawStatus s = frsmc_law_create(cut, n, &law);
        EXPECT(s == FRSMC_LAW_STATUS_TRUNCATED || s == FRSMC_LAW_STATUS_CORRUPTED);
        EXPECT(law == NULL);
        free(cut);
    }

    /* a corrupted byte in the payload: the checksum, named */
    unsigned char *bad = malloc(len);
    memcpy(bad, bytes, len);
    bad[len / 2] ^= 0x10;
    EXPECT(frsmc_law_create(bad, len, &law) == FRSMC_LAW_STATUS_CORRUPTED);
    char msg[256];
    EXPECT(frsmc_law_explain(bad, len, (uint8_t *)msg, sizeof msg) == FRSMC_LAW_STATUS_CORRUPTED);
    EXPECT(strstr(msg, "checksum") != NULL);
    /* a tiny message buffer is cut and still terminated */
    EXPECT(frsmc_law_explain(bad, len, (uint8_t *)msg, 4) == FRSMC_LAW_STATUS_CORRUPTED);
    EXPECT(strlen(msg) == 3);
    bad[0] = 'X';
    EXPECT(frsmc_law_create(bad, len, &law) == FRSMC_LAW_STATUS_CORRUPTED);
    free(bad);

    /* another version */
    EXPECT(frsmc_law_create(other, other_len, &law) == FRSMC_LAW_STATUS_VERSION);
    EXPECT(frsmc_law_explain(other, other_len, (uint8_t *)msg, sizeof msg) == FRSMC_LAW_STATUS_VERSION);
    /* a version 2 file (before the guidance): both versions named */
    EXPECT(strstr(msg, "format version 2; this runtime reads version 3") != NULL);

    /* a good file */
    EXPECT(frsmc_law_create(bytes, len, &law) == FRSMC_LAW_STATUS_OK);
    EXPECT(law != NULL);
    size_t channels = 0;
    EXPECT(frsmc_law_channel_count(law, &channels) == FRSMC_LAW_STATUS_OK);
    EXPECT(channels == 2);
    FrsmcLawChannelInfo info;
    EXPECT(frsmc_law_channel_info(law, 1, &info) == FRSMC_LAW_STATUS_OK);
    EXPECT(info.sample_time == 0.02 && info.states[0] == 4);
    /* a 3-state file: three states, the fourth slot 0 */
    EXPECT(info.n_states == 3 && info.states[3] == 0 && info.x_trim[3] == 0.0);
    EXPECT(frsmc_law_channel_info(law, 2, &info) == FRSMC_LAW_STATUS_NO_SUCH_CHANNEL);

    double x[6] = {0.01, -0.02, 0.1, 0.0, 0.03, -0.5};
    const uint8_t ok[6] = {1, 1, 1, 1, 1, 1};
    const double fins[2] = {0.0, 0.0};
    double r[2] = {0.2, -0.1};
    double u[2] = {0.0, 0.0};
    EXPECT(frsmc_law_step(law, 0.0, x, ok, 6, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_OK);
    double u0[2] = {u[0], u[1]};
    EXPECT(isfinite(u0[0]) && isfinite(u0[1]));

    /* NaN and inf measurements and references: refused, the last commands written again */
    double y[6];
    memcpy(y, x, sizeof y);
    y[3] = NAN;
    u[0] = u[1] = 99.0;
    EXPECT(frsmc_law_step(law, 0.02, y, ok, 6, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_NON_FINITE_MEASUREMENT);
    EXPECT(u[0] == u0[0] && u[1] == u0[1]);
    y[3] = INFINITY;
    EXPECT(frsmc_law_step(law, 0.02, y, ok, 6, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_NON_FINITE_MEASUREMENT);
    double rn[2] = {0.2, -INFINITY};
    EXPECT(frsmc_law_step(law, 0.02, x, ok, 6, rn, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_NON_FINITE_MEASUREMENT);

    /* wrong counts */
    EXPECT(frsmc_law_step(law, 0.02, x, ok, 5, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_WRONG_COUNT);
    EXPECT(frsmc_law_step(law, 0.02, x, ok, 6, r, 1, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_WRONG_COUNT);
    EXPECT(frsmc_law_step(law, 0.02, x, ok, 6, r, 2, fins, 2, 1.5, u, 1) == FRSMC_LAW_STATUS_WRONG_COUNT);

    /* time going backwards, standing still, or not a number */
    EXPECT(frsmc_law_step(law, -0.02, x, ok, 6, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_TIME_BACKWARDS);
    EXPECT(frsmc_law_step(law, 0.0, x, ok, 6, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_TIME_BACKWARDS);
    EXPECT(frsmc_law_step(law, NAN, x, ok, 6, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_TIME_BACKWARDS);

    /* null pointers on a step */
    EXPECT(frsmc_law_step(NULL, 0.02, x, ok, 6, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_NULL_POINTER);
    EXPECT(frsmc_law_step(law, 0.02, NULL, ok, 6, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_NULL_POINTER);
    EXPECT(frsmc_law_step(law, 0.02, x, ok, 6, NULL, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_NULL_POINTER);
    EXPECT(frsmc_law_step(law, 0.02, x, ok, 6, r, 2, fins, 2, 1.5, NULL, 2) == FRSMC_LAW_STATUS_NULL_POINTER);

    /* none of the refused steps moved the state: one sample taken */
    FrsmcLawChannelState st;
    EXPECT(frsmc_law_state(law, 0, &st) == FRSMC_LAW_STATUS_OK);
    EXPECT(st.samples == 1 && st.u == u0[0]);
    EXPECT(frsmc_law_state(law, 5, &st) == FRSMC_LAW_STATUS_NO_SUCH_CHANNEL);
    EXPECT(frsmc_law_state(NULL, 0, &st) == FRSMC_LAW_STATUS_NULL_POINTER);
    EXPECT(frsmc_law_state(law, 0, NULL) == FRSMC_LAW_STATUS_NULL_POINTER);

    /* a reset replays the first step exactly */
    EXPECT(frsmc_law_step(law, 0.02, x, ok, 6, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_OK);
    EXPECT(frsmc_law_reset(law) == FRSMC_LAW_STATUS_OK);
    EXPECT(frsmc_law_reset(NULL) == FRSMC_LAW_STATUS_NULL_POINTER);
    EXPECT(frsmc_law_step(law, 0.0, x, ok, 6, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_OK);
    EXPECT(u[0] == u0[0] && u[1] == u0[1]);

    EXPECT(strcmp(frsmc_law_status_message(FRSMC_LAW_STATUS_TIME_BACKWARDS),
                  "time is not after the last accepted step's: step refused") == 0);
    EXPECT(strcmp(frsmc_law_status_message(12345), "unknown status") == 0);

    frsmc_law_destroy(law);
    frsmc_law_destroy(NULL);

    /* ---- a filtered, scheduled controller (version 2's blocks) ---- */
    law = NULL;
    EXPECT(frsmc_law_create(filtered, filtered_len, &law) == FRSMC_LAW_STATUS_OK);
    EXPECT(frsmc_law_channel_info(law, 0, &info) == FRSMC_LAW_STATUS_OK);
    EXPECT(info.estimator == 2 && info.quantities == 3 && info.scheduled == 1);
    EXPECT(info.quantity_states[0] == 0 && info.quantity_states[2] == 2);
    size_t nm = 0;
    EXPECT(frsmc_law_measurement_count(law, &nm) == FRSMC_LAW_STATUS_OK && nm == 6);
    EXPECT(frsmc_law_measurement_count(law, NULL) == FRSMC_LAW_STATUS_NULL_POINTER);
    uint8_t due0[6] = {1, 1, 1, 1, 1, 1};   /* sample 0: every instrument */
    uint8_t due1[6] = {0, 1, 0, 0, 1, 0};   /* sample 1: the gyros only */
    double ys[6] = {0.01, -0.02, 0.1, 0.0, 0.03, -0.5};
    double fin[2] = {0.01, -0.02};
    EXPECT(frsmc_law_step(law, 0.0, ys, due0, 6, r, 2, fin, 2, 1.2, u, 2) == FRSMC_LAW_STATUS_OK);
    EXPECT(isfinite(u[0]) && isfinite(u[1]));
    FrsmcLawChannelState before;
    EXPECT(frsmc_law_state(law, 1, &before) == FRSMC_LAW_STATUS_OK);

    /* measurements of the wrong count, fins of the wrong count */
    EXPECT(frsmc_law_step(law, 0.02, ys, due1, 5, r, 2, fin, 2, 1.2, u, 2) == FRSMC_LAW_STATUS_WRONG_COUNT);
    EXPECT(frsmc_law_step(law, 0.02, ys, due1, 7, r, 2, fin, 2, 1.2, u, 2) == FRSMC_LAW_STATUS_WRONG_COUNT);
    EXPECT(frsmc_law_step(law, 0.02, ys, due1, 6, r, 2, fin, 1, 1.2, u, 2) == FRSMC_LAW_STATUS_WRONG_COUNT);
    /* a flag saying arrived where the file's pattern has nothing due, or not 0 or 1 */
    uint8_t early[6] = {1, 1, 0, 0, 1, 0};  /* the DVL-like instrument 0 is due at sample 0 only */
    EXPECT(frsmc_law_step(law, 0.02, ys, early, 6, r, 2, fin, 2, 1.2, u, 2) == FRSMC_LAW_STATUS_ARRIVAL);
    uint8_t two[6] = {0, 2, 0, 0, 1, 0};
    EXPECT(frsmc_law_step(law, 0.02, ys, two, 6, r, 2, fin, 2, 1.2, u, 2) == FRSMC_LAW_STATUS_ARRIVAL);
    /* a non-finite fin or speed refuses the step; time going backwards too */
    double fin_bad[2] = {0.01, INFINITY};
    EXPECT(frsmc_law_step(law, 0.02, ys, due1, 6, r, 2, fin_bad, 2, 1.2, u, 2) ==
           FRSMC_LAW_STATUS_NON_FINITE_MEASUREMENT);
    EXPECT(frsmc_law_step(law, 0.02, ys, due1, 6, r, 2, fin, 2, NAN, u, 2) == FRSMC_LAW_STATUS_NON_FINITE_MEASUREMENT);
    EXPECT(frsmc_law_step(law, -1.0, ys, due1, 6, r, 2, fin, 2, 1.2, u, 2) == FRSMC_LAW_STATUS_TIME_BACKWARDS);
    EXPECT(frsmc_law_step(law, 0.02, ys, NULL, 6, r, 2, fin, 2, 1.2, u, 2) == FRSMC_LAW_STATUS_NULL_POINTER);
    EXPECT(frsmc_law_step(law, 0.02, ys, due1, 6, r, 2, NULL, 2, 1.2, u, 2) == FRSMC_LAW_STATUS_NULL_POINTER);
    /* none of them moved the state */
    FrsmcLawChannelState after;
    EXPECT(frsmc_law_state(law, 1, &after) == FRSMC_LAW_STATUS_OK);
    EXPECT(after.samples == 1 && memcmp(after.x_hat, before.x_hat, sizeof after.x_hat) == 0);

    /* NaN and inf readings (the documented rule): flagged arrived, dropped as a dropout and
     * the step runs on the others; flagged not arrived, ignored */
    double yn[6] = {NAN, -0.02, 0.1, 0.0, INFINITY, -0.5};
    EXPECT(frsmc_law_step(law, 0.02, yn, due1, 6, r, 2, fin, 2, 1.2, u, 2) == FRSMC_LAW_STATUS_READING_DROPPED);
    EXPECT(isfinite(u[0]) && isfinite(u[1]));
    EXPECT(frsmc_law_state(law, 1, &after) == FRSMC_LAW_STATUS_OK);
    EXPECT(after.samples == 2 && isfinite(after.x_hat[0]) && isfinite(after.x_hat[1]) && isfinite(after.x_hat[2]));
    uint8_t gyro0[6] = {0, 0, 0, 0, 1, 0}; /* sample 2: channel 0's gyro missing, NaN value unread */
    double yg[6] = {NAN, NAN, NAN, 0.0, 0.03, NAN};
    EXPECT(frsmc_law_step(law, 0.04, yg, gyro0, 6, r, 2, fin, 2, 1.2, u, 2) == FRSMC_LAW_STATUS_OK);
    EXPECT(isfinite(u[0]) && isfinite(u[1]));
    EXPECT(strcmp(frsmc_law_status_message(FRSMC_LAW_STATUS_READING_DROPPED),
                  "a non-finite reading was dropped; the step ran on the others") == 0);
    frsmc_law_destroy(law);

    /* ---- the guidance (version 3's block) ---- */
    FrsmcLawGuidance g;
    memset(&g, 0, sizeof g);
    EXPECT(frsmc_law_create(bytes, len, &law) == FRSMC_LAW_STATUS_OK);
    /* a file without guidance */
    EXPECT(frsmc_law_guide(law, 0.0, 0.0, 0.0, 20.0, 0.0, NAN, &g) == FRSMC_LAW_STATUS_NO_GUIDANCE);
    frsmc_law_destroy(law);
    law = NULL;
    EXPECT(frsmc_law_create(guided, guided_len, &law) == FRSMC_LAW_STATUS_OK);
    EXPECT(frsmc_law_guide(NULL, 0.0, 0.0, 0.0, 20.0, 0.0, NAN, &g) == FRSMC_LAW_STATUS_NULL_POINTER);
    EXPECT(frsmc_law_guide(law, 0.0, 0.0, 0.0, 20.0, 0.0, NAN, NULL) == FRSMC_LAW_STATUS_NULL_POINTER);
    /* no fix yet: nothing written, the mission not started */
    EXPECT(frsmc_law_guide(law, 0.0, NAN, 0.0, 20.0, 0.0, NAN, &g) == FRSMC_LAW_STATUS_NON_FINITE_FIX);
    EXPECT(g.sample_time == 0.0);
    EXPECT(frsmc_law_guide(law, 0.02, 0.0, 0.0, 20.0, 0.0, NAN, &g) == FRSMC_LAW_STATUS_OK);
    EXPECT(g.heading_channel == 0 && g.depth_channel == 1 && g.sample_time == 0.02 && g.mission == 0);
    EXPECT(isfinite(g.heading) && isfinite(g.depth) && g.leg == 0);
    FrsmcLawGuidance g0 = g;
    /* time backwards or not finite: refused, nothing written */
    g.heading = 99.0;
    EXPECT(frsmc_law_guide(law, 0.02, 1.0, 0.0, 20.0, 0.0, NAN, &g) == FRSMC_LAW_STATUS_TIME_BACKWARDS);
    EXPECT(frsmc_law_guide(law, NAN, 1.0, 0.0, 20.0, 0.0, NAN, &g) == FRSMC_LAW_STATUS_TIME_BACKWARDS);
    EXPECT(g.heading == 99.0);
    /* a dropped fix: the state held, the held references written (the same at each) */
    EXPECT(frsmc_law_guide(law, 0.04, INFINITY, 0.0, 20.0, 0.0, NAN, &g) == FRSMC_LAW_STATUS_NON_FINITE_FIX);
    FrsmcLawGuidance gh = g;
    EXPECT(isfinite(gh.heading) && isfinite(gh.depth) && gh.leg == g0.leg);
    EXPECT(frsmc_law_guide(law, 0.06, 1.0, NAN, 20.0, 0.0, NAN, &g) == FRSMC_LAW_STATUS_NON_FINITE_FIX);
    EXPECT(g.heading == gh.heading && g.depth == gh.depth && g.mission == 0);
    EXPECT(frsmc_law_guide(law, 0.08, 0.1, 0.0, 20.0, 0.0, NAN, &g) == FRSMC_LAW_STATUS_OK);
    EXPECT(isfinite(g.heading) && isfinite(g.depth));
    EXPECT(strcmp(frsmc_law_status_message(FRSMC_LAW_STATUS_NO_GUIDANCE), "the controller file carries no guidance") == 0);
    /* a reset starts the mission again (time from scratch) */
    EXPECT(frsmc_law_reset(law) == FRSMC_LAW_STATUS_OK);
    EXPECT(frsmc_law_guide(law, 0.0, 0.0, 0.0, 20.0, 0.0, NAN, &g) == FRSMC_LAW_STATUS_OK);
    frsmc_law_destroy(law);

    /* ---- channels of 4 states: the heave block beside the padded heading channel ---- */
    law = NULL;
    EXPECT(frsmc_law_create(envelope, envelope_len, &law) == FRSMC_LAW_STATUS_OK);
    EXPECT(frsmc_law_explain(envelope, envelope_len, (uint8_t *)msg, sizeof msg) == FRSMC_LAW_STATUS_OK);
    EXPECT(frsmc_law_channel_info(law, 0, &info) == FRSMC_LAW_STATUS_OK);
    /* heading: (v, r, psi) and the surge u padded on */
    EXPECT(info.n_states == 4 && info.states[0] == 7 && info.states[2] == 5 && info.states[3] == 0);
    EXPECT(info.estimator == 0 && info.quantities == 4 && info.quantity_states[3] == 3);
    EXPECT(frsmc_law_channel_info(law, 1, &info) == FRSMC_LAW_STATUS_OK);
    /* depth: (w, q, theta, z) */
    EXPECT(info.n_states == 4 && info.states[0] == 8 && info.states[3] == 2 && info.quantities == 4);
    EXPECT(frsmc_law_measurement_count(law, &nm) == FRSMC_LAW_STATUS_OK && nm == 8);
    double x4[8] = {0.01, -0.02, 0.1, 0.0, 0.0, 0.03, -0.05, -0.5};
    const uint8_t ok4[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    EXPECT(frsmc_law_step(law, 0.0, x4, ok4, 8, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_OK);
    EXPECT(isfinite(u[0]) && isfinite(u[1]));
    double u4[2] = {u[0], u[1]};
    /* the 3-state count is refused; so is a padded state that is not finite (it is still read,
     * as every state of a channel without an estimator) or missing */
    EXPECT(frsmc_law_step(law, 0.02, x4, ok4, 6, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_WRONG_COUNT);
    double x4n[8];
    memcpy(x4n, x4, sizeof x4n);
    x4n[3] = NAN;
    u[0] = u[1] = 99.0;
    EXPECT(frsmc_law_step(law, 0.02, x4n, ok4, 8, r, 2, fins, 2, 1.5, u, 2) ==
           FRSMC_LAW_STATUS_NON_FINITE_MEASUREMENT);
    EXPECT(u[0] == u4[0] && u[1] == u4[1]);
    const uint8_t miss4[8] = {1, 1, 1, 0, 1, 1, 1, 1};
    EXPECT(frsmc_law_step(law, 0.02, x4, miss4, 8, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_ARRIVAL);
    /* the padded state's value does not move the heading command (its coefficient is 0) */
    FrsmcLawChannelState s4;
    EXPECT(frsmc_law_step(law, 0.02, x4, ok4, 8, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_OK);
    double u_step2 = u[0];
    EXPECT(frsmc_law_state(law, 1, &s4) == FRSMC_LAW_STATUS_OK);
    EXPECT(s4.samples == 2 && s4.x_hat[0] == x4[4] && s4.x_hat[3] == x4[7]);
    EXPECT(frsmc_law_reset(law) == FRSMC_LAW_STATUS_OK);
    x4n[3] = 1.0e3;
    EXPECT(frsmc_law_step(law, 0.0, x4n, ok4, 8, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_OK);
    EXPECT(u[0] == u4[0]);
    EXPECT(frsmc_law_step(law, 0.02, x4n, ok4, 8, r, 2, fins, 2, 1.5, u, 2) == FRSMC_LAW_STATUS_OK);
    EXPECT(u[0] == u_step2);
    frsmc_law_destroy(law);

    /* a file of 5 states per channel: unsupported, named */
    law = NULL;
    EXPECT(frsmc_law_create(five, five_len, &law) == FRSMC_LAW_STATUS_UNSUPPORTED && law == NULL);
    EXPECT(frsmc_law_explain(five, five_len, (uint8_t *)msg, sizeof msg) == FRSMC_LAW_STATUS_UNSUPPORTED);
    EXPECT(strstr(msg, "measure 5 states; this runtime reads channels of 3 to 4") != NULL);

    free(bytes);
    free(other);
    free(filtered);
    free(guided);
    free(envelope);
    free(five);
    if (failures) {
        fprintf(stderr, "%d checks failed\n", failures);
        return 1;
    }
    printf("bad_input: all checks passed\n");
    return 0;
}
