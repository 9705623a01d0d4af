/*
 * javelin_model.h -- the plugin ABI of the javelin flight simulator, version 1.
 *
 * A plugin is a shared library (.so, .dylib, .dll) that exports one function:
 *
 *     const JavelinModelV1 *javelin_model_v1(void);
 *
 * returning a pointer to a static descriptor that lives as long as the library. The host reads
 * abi_version first and refuses anything but JAVELIN_ABI_VERSION; then it checks every pointer and number
 * and probes coefficients() over alpha -180..180 deg and air speeds 5..45 m/s before it accepts the model.
 *
 * Conventions (the same as the TOML format):
 *   - SI units: kg, m, m^2, kg m^2, m/s. Angles in radians.
 *   - alpha_rad is the angle of attack relative to the air, in (-pi, pi]: the javelin's long axis minus the
 *     direction of the air-relative velocity, nose-up positive.
 *   - cl is perpendicular to the air-relative velocity (positive "up" for positive alpha), cd along it
 *     (opposing the motion, >= 0), cm about the point moment_reference_from_tip_m, nose-up positive.
 *     Forces are coefficient * 0.5 rho V^2 * reference_area_m2; the moment also * reference_length_m.
 *   - Symmetry is the plugin's business: give the coefficients for negative alpha too.
 *   - pitch_damping_cmq: moment coefficient per unit of q l / (2 V); 0 for none.
 *
 * coefficients() must be thread-safe (the host flies maps on every core), must write only *out, and returns
 * 0 on success. Any other value is an error: the flight ends with a message naming the plugin, alpha and
 * speed, and the program goes on. Non-finite values are errors too.
 *
 * Plugins are trusted code: they run inside the program with its rights. The host loads them only from
 * paths the user gives and from the model directories. It never unloads a library once loaded.
 */
#ifndef JAVELIN_MODEL_H
#define JAVELIN_MODEL_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define JAVELIN_ABI_VERSION 1u

typedef struct JavelinCoefficients {
    double cl;
    double cd;
    double cm;
} JavelinCoefficients;

typedef struct JavelinModelV1 {
    uint32_t abi_version;            /* = JAVELIN_ABI_VERSION; always the first field */
    const char *name;                /* NUL-terminated UTF-8 */
    const char *maker;               /* NUL-terminated UTF-8 */
    double mass_kg;
    double length_m;
    double diameter_m;
    double cg_from_tip_m;            /* inside (0, length_m) */
    double pitch_inertia_kgm2;       /* about the CG */
    double reference_area_m2;
    double reference_length_m;
    double moment_reference_from_tip_m;
    double pitch_damping_cmq;
    int32_t (*coefficients)(double alpha_rad, double airspeed_mps, JavelinCoefficients *out);
} JavelinModelV1;

#if defined(_WIN32)
#define JAVELIN_EXPORT __declspec(dllexport)
#else
#define JAVELIN_EXPORT __attribute__((visibility("default")))
#endif

JAVELIN_EXPORT const JavelinModelV1 *javelin_model_v1(void);

#ifdef __cplusplus
}
#endif

#endif /* JAVELIN_MODEL_H */
