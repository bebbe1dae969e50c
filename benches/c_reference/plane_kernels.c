/* Plain C reference kernels for the plane benches, measured beside vitreous
 * in the same run (see run.sh): projection into a freshly allocated
 * buffer, and the proximity filter (keep |n.p + d| <= 4) by branch-free
 * compaction, both in f64 from f32 input, on two OpenMP threads.
 *
 * usage: plane_kernels <binary little-endian PLY of x, y, z floats>
 */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define ITERATIONS 2000

static const double A = 0.028344755192329624, B = -0.5747207168510667,
                    C = -0.8178585895344518, D = 555.4890362620131;

static double now_ms(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

static int by_value(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *times) {
    qsort(times, ITERATIONS, sizeof(double), by_value);
    return times[ITERATIONS / 2];
}

/* The payload of a PLY written by vitreous for positions only. */
static float *read_points(const char *path, size_t *count) {
    FILE *file = fopen(path, "rb");
    if (!file) return NULL;
    char line[256];
    while (fgets(line, sizeof line, file)) {
        sscanf(line, "element vertex %zu", count);
        if (strcmp(line, "end_header\n") == 0) break;
    }
    float *points = malloc(*count * 12);
    size_t read = fread(points, 12, *count, file);
    fclose(file);
    return read == *count ? points : NULL;
}

static double project(const float *p, size_t n) {
    double start = now_ms();
    float *out = malloc(n * 12);
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < n; i++) {
        double x = p[3 * i], y = p[3 * i + 1], z = p[3 * i + 2];
        double e = A * x + B * y + C * z + D;
        out[3 * i] = (float)(x - A * e);
        out[3 * i + 1] = (float)(y - B * e);
        out[3 * i + 2] = (float)(z - C * e);
    }
    double elapsed = now_ms() - start;
    volatile float keep = out[n / 2];
    (void)keep;
    free(out);
    return elapsed;
}

static double filter(const float *p, size_t n) {
    double start = now_ms();
    float *out = malloc(n * 12);
    size_t kept[2] = {0, 0};
#pragma omp parallel num_threads(2)
    {
        int half = omp_get_thread_num();
        size_t low = half * n / 2, high = (half + 1) * n / 2, k = 0;
        float *w = out + 3 * low;
        for (size_t i = low; i < high; i++) {
            double e = A * p[3 * i] + B * p[3 * i + 1] + C * p[3 * i + 2] + D;
            memcpy(w + 3 * k, p + 3 * i, 12);
            k += fabs(e) <= 4.0;
        }
        kept[half] = k;
    }
    memmove(out + 3 * kept[0], out + 3 * (n / 2), kept[1] * 12);
    double elapsed = now_ms() - start;
    free(out);
    return elapsed;
}

int main(int argc, char **argv) {
    size_t n = 0;
    float *points = argc > 1 ? read_points(argv[1], &n) : NULL;
    if (!points) {
        fprintf(stderr, "usage: plane_kernels <positions-only binary PLY>\n");
        return 1;
    }
    double times[ITERATIONS];
    for (int i = 0; i < ITERATIONS; i++) times[i] = project(points, n);
    printf("C projection, fresh buffer, %zu points: median %.3f ms\n", n, median(times));
    for (int i = 0; i < ITERATIONS; i++) times[i] = filter(points, n);
    printf("C proximity filter, %zu points: median %.3f ms\n", n, median(times));
    free(points);
    return 0;
}
