/* Proof of identity: replays a run's recorded measurements and references through the C ABI
 * and checks that every command equals the simulator's recorded command bit for bit.
 *
 * Usage: replay CONTROLLER_FILE RECORDING
 *
 * The recording (written by tests/replay.rs from a `frsmc` run) is little-endian binary64:
 * the sample count S, the channel count C and the measurement count M (as doubles), then S
 * records of t, M measurements (each channel's quantities in turn: its instruments' readings
 * with an estimator, its three states without), M arrived flags (0 or 1), C references, C
 * fins applied over the period, the speed, and the C commands the simulator applied. All in
 * the law's coordinates (deviations from the trim). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "frsmc_law.h"

static unsigned char *read_file(const char *path, size_t *len) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        perror(path);
        exit(2);
    }
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = malloc(n > 0 ? (size_t)n : 1);
    if (!b || fread(b, 1, (size_t)n, f) != (size_t)n) {
        fprintf(stderr, "cannot read %s\n", path);
        exit(2);
    }
    fclose(f);
    *len = (size_t)n;
    return b;
}

static uint64_t bits(double x) {
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

int main(int argc, char **argv) {
    if (argc != 3) {
        fprintf(stderr, "usage: %s CONTROLLER_FILE RECORDING\n", argv[0]);
        return 2;
    }
    size_t len, rec_len;
    unsigned char *bytes = read_file(argv[1], &len);
    unsigned char *rec_bytes = read_file(argv[2], &rec_len);
    if (rec_len < 3 * sizeof(double) || rec_len % sizeof(double) != 0) {
        fprintf(stderr, "%s: not a recording\n", argv[2]);
        return 2;
    }
    double *rec = malloc(rec_len);
    memcpy(rec, rec_bytes, rec_len); /* aligned copy; the host is little-endian (checked below) */
    const uint16_t probe = 1;
    if (*(const unsigned char *)&probe != 1) {
        fprintf(stderr, "this replay reads little-endian recordings on a little-endian host\n");
        return 2;
    }
    size_t samples = (size_t)rec[0], channels = (size_t)rec[1], nm = (size_t)rec[2];
    size_t width = 1 + 2 * nm + 3 * channels + 1;
    if (channels == 0 || channels > FRSMC_LAW_MAX_CHANNELS || nm > FRSMC_LAW_MAX_CHANNELS * FRSMC_LAW_MAX_QUANTITIES ||
        rec_len / sizeof(double) != 3 + samples * width) {
        fprintf(stderr, "%s: %zu samples of %zu channels do not fit its %zu bytes\n", argv[2], samples, channels,
                rec_len);
        return 2;
    }

    FrsmcLaw *law = NULL;
    FrsmcLawStatus s = frsmc_law_create(bytes, len, &law);
    if (s != FRSMC_LAW_STATUS_OK) {
        char msg[256];
        frsmc_law_explain(bytes, len, (uint8_t *)msg, sizeof msg);
        fprintf(stderr, "%s: %s\n", argv[1], msg);
        return 1;
    }
    size_t n_channels = 0;
    frsmc_law_channel_count(law, &n_channels);
    if (n_channels != channels) {
        fprintf(stderr, "the controller has %zu channels, the recording %zu\n", n_channels, channels);
        return 1;
    }
    size_t n_measurements = 0;
    frsmc_law_measurement_count(law, &n_measurements);
    if (n_measurements != nm) {
        fprintf(stderr, "the controller takes %zu measurements, the recording has %zu\n", n_measurements, nm);
        return 1;
    }
    double u[FRSMC_LAW_MAX_CHANNELS];
    uint8_t arrived[FRSMC_LAW_MAX_CHANNELS * FRSMC_LAW_MAX_QUANTITIES];
    size_t mismatches = 0;
    for (size_t i = 0; i < samples; i++) {
        const double *r = rec + 3 + i * width;
        const double *ys = r + 1, *flags = ys + nm, *yd = flags + nm, *fins = yd + channels;
        const double speed = fins[channels], *expected = fins + channels + 1;
        for (size_t k = 0; k < nm; k++) {
            arrived[k] = (uint8_t)(flags[k] != 0.0);
        }
        s = frsmc_law_step(law, r[0], ys, arrived, nm, yd, channels, fins, channels, speed, u, channels);
        if (s != FRSMC_LAW_STATUS_OK) {
            fprintf(stderr, "sample %zu (t = %.17g): %s\n", i, r[0], frsmc_law_status_message((int32_t)s));
            return 1;
        }
        for (size_t j = 0; j < channels; j++) {
            if (bits(u[j]) != bits(expected[j])) {
                if (mismatches < 5) {
                    fprintf(stderr, "sample %zu (t = %.17g) channel %zu: %.17g, the simulator %.17g\n", i, r[0], j,
                            u[j], expected[j]);
                }
                mismatches++;
            }
        }
    }
    frsmc_law_destroy(law);
    free(bytes);
    free(rec_bytes);
    free(rec);
    if (mismatches) {
        fprintf(stderr, "%zu of %zu commands differ from the simulator's\n", mismatches, samples * channels);
        return 1;
    }
    printf("replayed %zu samples of %zu channels: every command bit-identical\n", samples, channels);
    return 0;
}
