/*
 * Broken plugins for the host's tests: one source, one flavour per -D flag.
 *   -DWRONG_VERSION  abi_version 2
 *   -DNO_SYMBOL      exports a differently named function
 *   -DERROR_RETURN   coefficients() returns 7 above 40 deg
 *   -DNAN_ALPHA      coefficients() gives cd = NaN at alpha between 59.5 and 60.5 deg
 *   -DNULL_NAME      name is a null pointer
 *   -DNULL_FN        coefficients is a null pointer
 *   -DBAD_CG         cg_from_tip_m outside the javelin
 *   -DLATE_ERROR     fine when probed at 5..45 m/s, but returns 3 at air speeds between 28 and 29 m/s
 *   -DNULL_DESC      javelin_model_v1() returns NULL
 *   -DHUGE_CM        coefficients() gives cm = 1e300 above 20 deg (a flight would never end)
 *   -DNEG_CD         coefficients() gives cd = -0.5
 *   -DESC_NAME       the name holds an ANSI escape sequence and a newline
 *   -DHUGE_DIAMETER  diameter_m = 100
 */
#include <math.h>
#include "javelin_model.h"

static int32_t coefficients(double alpha, double v, JavelinCoefficients *out) {
    double a = fabs(alpha);
#ifdef ERROR_RETURN
    if (a > 40.0 * M_PI / 180.0) return 7;
#endif
    out->cl = 0.2 * sin(2.0 * alpha);
    out->cd = 0.02 + 0.5 * sin(a) * sin(a);
    out->cm = -0.01 * sin(alpha);
#ifdef NAN_ALPHA
    if (a > 59.5 * M_PI / 180.0 && a < 60.5 * M_PI / 180.0) out->cd = NAN;
#endif
#ifdef HUGE_CM
    if (a > 20.0 * M_PI / 180.0) out->cm = 1e300;
#endif
#ifdef NEG_CD
    out->cd = -0.5;
#endif
#ifdef LATE_ERROR
    if (v > 28.0 && v < 29.0) return 3;
#endif
    (void)v;
    return 0;
}

static const JavelinModelV1 MODEL = {
#ifdef WRONG_VERSION
    2u,
#else
    JAVELIN_ABI_VERSION,
#endif
#ifdef NULL_NAME
    0,
#elif defined(ESC_NAME)
    "Broken\033[31m red\nsecond line",
#else
    "Broken",
#endif
    "tests",
#ifdef HUGE_DIAMETER
    0.8, 2.7, 100.0,
#else
    0.8, 2.7, 0.029,
#endif
#ifdef BAD_CG
    3.5,
#else
    0.99,
#endif
    0.42, 0.0783, 2.7, 0.99, 0.0,
#ifdef NULL_FN
    0,
#else
    coefficients,
#endif
};

#ifdef NO_SYMBOL
JAVELIN_EXPORT const JavelinModelV1 *javelin_model(void) { return &MODEL; }
#else
JAVELIN_EXPORT const JavelinModelV1 *javelin_model_v1(void) {
#ifdef NULL_DESC
    return 0;
#else
    return &MODEL;
#endif
}
#endif
