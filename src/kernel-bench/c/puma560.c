/* The plant's two kernels written straight in C from the project's equations
 * (shared paper notes, section 1, and src/puma560): forward dynamics of the
 * 3-DOF PUMA560 with the study's friction (49), disturbance (50) and the fault of
 * scenario paper1 (12 N.m on actuator 1 from t = 10 s), and one classic RK4 step
 * with the command held. The same libm calls as the Rust code (sin and cos of q2,
 * q3, q2 + q3; sin of 3 q1 and of each velocity). A benchmark's reference only:
 * the FMUs never link it. */
#include <math.h>

#define I1 1.43
#define I2 1.75
#define I3 1.38
#define I4 0.69
#define I5 0.372
#define I6 0.333
#define I7 0.298
#define I8 (-0.134)
#define I9 0.0238
#define I10 (-0.0213)
#define I11 (-0.0142)
#define I12 (-0.011)
#define I13 (-0.00379)
#define I15 0.00125
#define I16 0.00124
#define I18 0.000431
#define I21 (-0.0001)
#define I22 (-0.000058)
#define IM1 1.14
#define IM2 4.71
#define IM3 0.827
#define G1 (-37.2)
#define G2 (-8.44)
#define G3 1.02
#define G4 0.249
#define G5 (-0.0282)

/* q'' of M q'' + V + G + F + taud = tau0 + fault; 0 on success, -1 when a pivot
 * of the LDL^T factorization is not positive. */
int c_puma_acceleration(double t, const double q[3], const double qd[3],
                        const double tau0[3], double qdd[3]) {
    double s2 = sin(q[1]), c2 = cos(q[1]);
    double s3 = sin(q[2]), c3 = cos(q[2]);
    double s23 = sin(q[1] + q[2]), c23 = cos(q[1] + q[2]);
    double s223 = s2 * c23 + c2 * s23;
    double c223 = c2 * c23 - s2 * s23;

    double m11 = IM1 + I1 + I3 * c2 * c2 + I7 * s23 * s23 + I10 * s23 * c23
               + I11 * s2 * c2 + I21 * s23 * s23
               + 2.0 * (I5 * c2 * s23 + I12 * c2 * c23 + I15 * s23 * s23
                        + I16 * c2 * s23 + I22 * s23 * c23);
    double m12 = I4 * s2 + I8 * c23 + I9 * c2 + I13 * s23 - I18 * c23;
    double m13 = I8 * c23 + I13 * s23 - I18 * c23;
    double m22 = IM2 + I2 + I6 + 2.0 * (I5 * s3 + I12 * c3 + I15 + I16 * s3);
    double m23 = I5 * s3 + I6 + I12 * c3 + I16 * s3 + 2.0 * I15;
    double m33 = IM3 + I6 + 2.0 * I15;

    double one_m_2s23 = 1.0 - 2.0 * s23 * s23;
    double s23c23 = s23 * c23;
    double b112 = 2.0 * (-I3 * s2 * c2 + I5 * c223 + I7 * s23c23 - I12 * s223
                         + 2.0 * I15 * s23c23 + I16 * c223 + I21 * s23c23
                         + I22 * one_m_2s23)
                + I10 * one_m_2s23 + I11 * (1.0 - 2.0 * s2 * s2);
    double b113 = 2.0 * (I5 * c2 * c23 + I7 * s23c23 - I12 * c2 * s23
                         + 2.0 * I15 * s23c23 + I16 * c2 * c23 + I21 * s23c23
                         + I22 * one_m_2s23)
                + I10 * one_m_2s23;
    double b123 = 2.0 * (-I8 * s23 + I13 * c23 + I18 * s23);
    double b223 = 2.0 * (-I12 * s3 + I5 * c3 + I16 * c3);
    double c12 = I4 * c2 - I8 * s23 - I9 * s2 + I13 * c23 + I18 * s23;
    double w1 = qd[0] * qd[1], w2 = qd[0] * qd[2], w3 = qd[1] * qd[2];
    double u1 = qd[0] * qd[0], u2 = qd[1] * qd[1], u3 = qd[2] * qd[2];
    double v1 = b112 * w1 + b113 * w2 + b123 * w3 + c12 * u2 + 0.5 * b123 * u3;
    double v2 = b223 * w3 - 0.5 * b112 * u1 + 0.5 * b223 * u3;
    double v3 = -0.5 * b113 * u1 - 0.5 * b223 * u2;

    double g3 = G2 * s23 + G4 * c23 + G5 * s23;
    double g2 = G1 * c2 + G3 * s2 + g3;

    double f1 = 0.5 * qd[0] + sin(3.0 * q[0]);
    double f2 = 1.3 * qd[1] - 1.8 * (2.0 * s2 * c2);
    double f3 = -1.8 * qd[2] - 2.0 * s3;
    double d1_ = 0.5 * sin(qd[0]), d2_ = 1.1 * sin(qd[1]), d3_ = 0.15 * sin(qd[2]);

    double fault1 = t < 10.0 ? 0.0 : 12.0;
    double r1 = (tau0[0] + fault1) - v1 - 0.0 - (f1 + d1_);
    double r2 = (tau0[1] + 0.0) - v2 - g2 - (f2 + d2_);
    double r3 = (tau0[2] + 0.0) - v3 - g3 - (f3 + d3_);

    double d1 = m11;
    if (!(d1 > 0.0)) return -1;
    double l21 = m12 / d1, l31 = m13 / d1;
    double d2 = m22 - l21 * m12;
    if (!(d2 > 0.0)) return -1;
    double l32 = (m23 - l31 * m12) / d2;
    double d3 = m33 - l31 * m13 - l32 * l32 * d2;
    if (!(d3 > 0.0)) return -1;
    double y1 = r1;
    double y2 = r2 - l21 * y1;
    double y3 = r3 - l31 * y1 - l32 * y2;
    double x3 = y3 / d3;
    double x2 = y2 / d2 - l32 * x3;
    double x1 = y1 / d1 - l21 * x2 - l31 * x3;
    qdd[0] = x1;
    qdd[1] = x2;
    qdd[2] = x3;
    return 0;
}

/* One classic RK4 step of length dt from (q, qd) at t, tau0 held; 0 on success. */
int c_puma_rk4(double t, const double q[3], const double qd[3],
               const double tau0[3], double dt, double q_out[3], double qd_out[3]) {
    double half = 0.5 * dt;
    double k1a[3], k2a[3], k3a[3], k4a[3], k2v[3], k3v[3], k4v[3];
    double sq[3], sqd[3];
    int i;
    if (c_puma_acceleration(t, q, qd, tau0, k1a)) return -1;
    for (i = 0; i < 3; i++) {
        sq[i] = q[i] + half * qd[i];
        sqd[i] = qd[i] + half * k1a[i];
        k2v[i] = sqd[i];
    }
    if (c_puma_acceleration(t + half, sq, sqd, tau0, k2a)) return -1;
    for (i = 0; i < 3; i++) {
        sq[i] = q[i] + half * k2v[i];
        sqd[i] = qd[i] + half * k2a[i];
        k3v[i] = sqd[i];
    }
    if (c_puma_acceleration(t + half, sq, sqd, tau0, k3a)) return -1;
    for (i = 0; i < 3; i++) {
        sq[i] = q[i] + dt * k3v[i];
        sqd[i] = qd[i] + dt * k3a[i];
        k4v[i] = sqd[i];
    }
    if (c_puma_acceleration(t + dt, sq, sqd, tau0, k4a)) return -1;
    double w = dt / 6.0;
    for (i = 0; i < 3; i++) {
        q_out[i] = q[i] + w * (qd[i] + 2.0 * (k2v[i] + k3v[i]) + k4v[i]);
        qd_out[i] = qd[i] + w * (k1a[i] + 2.0 * (k2a[i] + k3a[i]) + k4a[i]);
    }
    return 0;
}
