/* pd.c: the PD law with gravity compensation of firmware/pd.py, in 16-bit fixed point.
 *
 *     tau = G(q) - Kp e - Kd e',   v = h3 tau + h2 q'   (e = q - q_d on the paper's 4-3-4 path)
 *
 * written for the smc68k board with its support package (emulator/rom/bsp: board.h,
 * crt0.S, board.ld) as a 68000 programmer writes fixed point: every value a 16-bit word
 * in a scale of its own, a product MULS.W (16 x 16 -> 32 bits) and an arithmetic shift
 * back, a quotient DIVU.W/DIVS.W; no float at run time (the gains below are folded from
 * their SI values by the compiler).  Build and run:
 *
 *     smc68k bsp --build firmware/c/pd.c --out build/pd
 *     smc68k run --image build/pd/pd.elf
 *
 * Scales (int16 words unless said):
 *   angles, errors   encoder counts of the joint: 2000 counts x 60 (gear) per turn,
 *                    19,098.6 counts/rad; positions from home in a 32-bit count
 *   speeds           counts per sample (the difference of two readings); desired speed
 *                    and e' in 1/16 count per sample (Q4)
 *   torques          1/128 N m (Q7)       volts   1/2048 V (Q11)
 *   cos, sin         Q14                  path time s in a segment: Q15 of [0, 1)
 */
#include "board.h"

#define PI 3.14159265358979323846
#define COUNTS_PER_RAD (2000.0 * 60.0 / (2.0 * PI))
#define PERIOD_S 0.015                         /* SAMPLE_PERIOD_CLOCKS at 8 MHz */
#define SPEED_UNIT (COUNTS_PER_RAD * PERIOD_S) /* counts per sample at 1 rad/s: 286.5 */
/* x in Q n, rounded to nearest at compile time */
#define Q(x, n) ((int16_t)((x) * (double)(1L << (n)) + ((x) < 0 ? -0.5 : 0.5)))

/* ---- the gains of firmware/pd.py (PDConfig), in the words' scales ---------------------- */
/* Kp (N m/rad) per count, Q7 N m, kept in Q12: tau_Q7 = KP * e >> 12 */
static const int16_t KP[2] = {Q(450.0 * 128 / COUNTS_PER_RAD, 12), Q(230.0 * 128 / COUNTS_PER_RAD, 12)};
/* Kd (N m s/rad) per Q4 count/sample, Q7 N m, kept in Q12 */
static const int16_t KD[2] = {Q(90.0 * 128 / (16 * SPEED_UNIT), 12), Q(46.0 * 128 / (16 * SPEED_UNIT), 12)};
/* gravity of the unloaded arm: k1 = (m1 lc1 + m2 L1) g, k2 = m2 lc2 g, in Q7 N m */
#define K1 Q((12.3 * 0.18 + 10.9 * 0.36) * 9.81, 7)
#define K2 Q(10.9 * 0.12 * 9.81, 7)
/* the drive (Table III): h3 (V/N m) from Q7 N m to Q11 V, in Q15 */
static const int16_t H3[2] = {Q(0.027 * 16, 15), Q(0.016 * 16, 15)};
/* h2 (V s/rad) per count/sample, Q11 V, kept in Q10 */
static const int16_t H2[2] = {Q(3.5 * 2048 / SPEED_UNIT, 10), Q(3.04 * 2048 / SPEED_UNIT, 10)};
/* D/A codes per volt (4096 codes over +-10 V) from Q11 V, in Q15 */
#define CODES_PER_Q11 Q(204.8 / 2048, 15)

/* ---- the paper's path (firmware/trajectory.py, Trajectory434) --------------------------
 * Both joints move pi/2 = 30,000 counts: lift-off 10 % in 0.6 s, travel to 90 % in 1.8 s,
 * set-down in 0.6 s.  Per segment p(s) = sum a_k s^k counts from the start, s the
 * segment's time fraction: a_k = c_k T^k of trajectory.coefficients() in counts, whole
 * numbers for this path; dp/ds's coefficients k a_k beside them. */
#define HOME1_COUNTS (-10000)                  /* joint 1 starts at -30 degrees */
#define SEGMENTS 3
static const uint16_t SEG_TICKS[SEGMENTS] = {40, 120, 40};   /* 0.6, 1.8, 0.6 s */
static const int16_t POS[SEGMENTS][5] = {
    {0, 0, 0, 5500, -2500}, {3000, 19500, 13500, -9000, 0}, {27000, 6500, -1500, -4500, 2500}};
static const int16_t DPDS[SEGMENTS][4] = {
    {0, 0, 16500, -10000}, {19500, 27000, -27000, 0}, {6500, -3000, -13500, 10000}};
/* from dp/ds to Q4 counts per sample: 16 / ticks of the segment, in Q15 */
static const int16_t SPEED_OF[SEGMENTS] = {Q(16.0 / 40, 15), Q(16.0 / 120, 15), Q(16.0 / 40, 15)};
#define FINAL_COUNTS 30000

/* ---- the values a run can probe by name (smc68k run --probe NAME:int16:SCALE) --------- */
int16_t qd[2];          /* desired position, counts from home */
int16_t e[2];           /* tracking error, counts (x 5.236e-5 rad) */
int16_t e_dot[2];       /* its rate, Q4 counts per sample */
int16_t tau[2];         /* joint torque, Q7 N m (x 0.0078125) */
int16_t volts[2];       /* amplifier input, Q11 V (x 0.00048828125) */
int16_t dac[2];         /* the D/A codes written */

static int32_t position[2];     /* counts from home, the 16-bit ports' differences summed */
static uint16_t previous[2];    /* the last readings */
static uint8_t powered;         /* nonzero after the first sample */

static inline int32_t muls(int16_t a, int16_t b)          /* MULS.W: 16 x 16 -> 32 bits */
{
    int32_t r = a;
    __asm__("muls.w %1,%0" : "+d"(r) : "dmi"(b));
    return r;
}

static inline int16_t mul_shift(int16_t a, int16_t b, int shift)
{
    return (int16_t)(muls(a, b) >> shift);                 /* the product back in scale */
}

static inline int16_t saturate(int32_t x)
{
    return x > 32767 ? 32767 : x < -32768 ? -32768 : (int16_t)x;
}

static inline uint16_t divu(uint32_t num, uint16_t den)  /* DIVU.W: the quotient fits 16 bits */
{
    __asm__("divu.w %1,%0" : "+d"(num) : "dmi"(den));
    return (uint16_t)num;
}

static inline int16_t divs(int32_t num, int16_t den)     /* DIVS.W: the quotient fits 16 bits */
{
    __asm__("divs.w %1,%0" : "+d"(num) : "dmi"(den));
    return (int16_t)num;
}

/* sin of a binary angle (65536 a turn), Q14: A z + B z^3 + C z^5 on the quadrant, fitted
 * with sin(pi/2) = 1 (error under 3e-4) */
static int16_t sin_q14(uint16_t angle)
{
    uint16_t x = angle & 0x3FFF;
    if (angle & 0x4000)
        x = 0x4000 - x;
    int16_t z = (int16_t)x;                        /* Q14 fraction of the quarter turn */
    int16_t w = mul_shift(z, z, 14);
    int16_t t = Q(-0.6421070, 14) + mul_shift(Q(0.0717703, 14), w, 14);
    t = Q(1.5703368, 14) + mul_shift(t, w, 14);
    int16_t r = mul_shift(z, t, 14);
    return (angle & 0x8000) ? -r : r;
}

/* cos of an angle in counts (120,000 a turn), Q14 */
static int16_t cos_counts(int32_t counts)
{
    while (counts >= 60000)
        counts -= 120000;
    while (counts < -60000)
        counts += 120000;
    int16_t angle = divs(counts * 1024, 1875);     /* 65536 / 120000 = 1024 / 1875 */
    return sin_q14((uint16_t)angle + 0x4000);
}

/* the path at timer tick n: position (counts) and speed (Q4 counts/sample), per joint */
static void desired(uint32_t tick, int16_t *pos, int16_t *speed)
{
    for (int k = 0; k < SEGMENTS; k++) {
        if (tick < SEG_TICKS[k]) {
            int16_t s = (int16_t)divu(tick << 15, SEG_TICKS[k]);
            const int16_t *a = POS[k], *b = DPDS[k];
            int16_t p = a[4], v = b[3];
            for (int i = 3; i >= 0; i--)
                p = a[i] + mul_shift(p, s, 15);
            for (int i = 2; i >= 0; i--)
                v = b[i] + mul_shift(v, s, 15);
            *pos = p;
            *speed = mul_shift(v, SPEED_OF[k], 15);
            return;
        }
        tick -= SEG_TICKS[k];
    }
    *pos = FINAL_COUNTS;                           /* set down: held at rest */
    *speed = 0;
}

void timer_handler(void)
{
    uint16_t reading[2] = {ENC1, ENC2};
    uint32_t tick = TIMER_TCNT;
    int16_t omega[2], pos_d, speed_d;

    if (!powered) {            /* the counters counted from home: start at the first reading */
        for (int j = 0; j < 2; j++) {
            position[j] = (int16_t)reading[j];
            previous[j] = reading[j];
        }
        powered = 1;
    }
    for (int j = 0; j < 2; j++) {
        omega[j] = (int16_t)(reading[j] - previous[j]);   /* wrap-safe modulo 2^16 */
        previous[j] = reading[j];
        position[j] += omega[j];
    }
    desired(tick, &pos_d, &speed_d);       /* both joints follow the same path here */

    int32_t theta1 = position[0] + HOME1_COUNTS;
    int16_t c12 = cos_counts(theta1 + position[1]);
    int16_t g2 = mul_shift(K2, c12, 14);
    int16_t gravity[2] = {mul_shift(K1, cos_counts(theta1), 14) + g2, g2};

    for (int j = 0; j < 2; j++) {
        qd[j] = pos_d;
        e[j] = saturate(position[j] - pos_d);
        e_dot[j] = saturate(((int32_t)omega[j] << 4) - speed_d);
        int32_t t = (int32_t)gravity[j] - (muls(KP[j], e[j]) >> 12)
                    - (muls(KD[j], e_dot[j]) >> 12);
        tau[j] = saturate(t);
        volts[j] = saturate((int32_t)mul_shift(H3[j], tau[j], 15)
                            + (muls(H2[j], omega[j]) >> 10));
        int32_t code = DAC_MID + ((muls(volts[j], CODES_PER_Q11) + (1L << 14)) >> 15);
        dac[j] = code < 0 ? 0 : code > DAC_MAX ? DAC_MAX : (int16_t)code;
    }
    DAC1 = (uint16_t)dac[0];
    DAC2 = (uint16_t)dac[1];
}
