/*
 * A prototype men's javelin as a C plugin: a short analytic slender-body model.
 *
 * Build:  cc -shared -fPIC -O2 -o libprototype.so prototype.c -lm
 * Fly:    javelin fly --model ./libprototype.so
 *
 * Normal force: linear (forebody) plus viscous cross-flow; axial force: skin friction. The centre of
 * pressure sits 6 cm behind the CG, so the moment is nose-down for positive alpha: a stable javelin.
 */
#include <math.h>
#include "javelin_model.h"

static int32_t coefficients(double alpha, double airspeed_mps, JavelinCoefficients *out) {
    (void)airspeed_mps;
    if (out == 0) return -2;
    const double s = sin(alpha), c = cos(alpha);
    const double cn = 0.045 * sin(2.0 * alpha) * 0.5 + 0.30 * s * fabs(s); /* normal force coefficient */
    const double ca = 0.018 * c * fabs(c);                                  /* axial force coefficient */
    out->cl = cn * c - ca * s;
    out->cd = cn * s + ca * c;
    if (out->cd < 0.0) out->cd = -out->cd;
    out->cm = -cn * 0.06 / 2.7;                                              /* lever / reference length */
    return 0;
}

static const JavelinModelV1 MODEL = {
    JAVELIN_ABI_VERSION,
    "Prototype C-1 (men, C plugin)",
    "Example Javelins Ltd",
    0.800, 2.70, 0.030, 1.00, 0.43,
    0.081, 2.70, 1.00, -0.15,
    coefficients,
};

JAVELIN_EXPORT const JavelinModelV1 *javelin_model_v1(void) { return &MODEL; }
