/* The typed layer of the RX-90 controller example over the modules robotc generated
 * (c/generated/RX90_ctc.{h,c}: computed torque, c/generated/RX90_ddm.{h,c}: the direct
 * dynamic model). No allocation. */
#ifndef RX90_CONTROLLER_H
#define RX90_CONTROLLER_H

#define RX90_N 6

/* One line of the dynamic table (guide 5.4.1.2). */
struct rx90_link {
    double xx, xy, xz, yy, yz, zz, mx, my, mz, m, ia, fv, fs;
};

/* The robot's numeric parameters: geometry, gravity along z0, links 1 to 6. */
struct rx90_params {
    double d3, rl4, g3;
    struct rx90_link links[RX90_N];
};

struct rx90_state {
    double q[RX90_N], qp[RX90_N];
};

struct rx90_reference {
    double q[RX90_N], qp[RX90_N], qdp[RX90_N];
};

struct rx90_controller {
    struct rx90_params params;
    double kp[RX90_N], kd[RX90_N];
};

/* A rigid body: mass m, centre of mass c, principal central inertia i, at the frame's origin. */
struct rx90_link rx90_body(double m, const double c[3], const double i[3]);

/* The computed-torque law (guide 3.121-3.124). */
void rx90_torque(const struct rx90_controller *c, const struct rx90_state *s, const struct rx90_reference *r,
                 double torque[RX90_N]);

/* The robot's joint accelerations under torque (the generated direct dynamic model). */
void rx90_acceleration(const struct rx90_params *p, const struct rx90_state *s, const double torque[RX90_N],
                       double qdp[RX90_N]);

#endif
