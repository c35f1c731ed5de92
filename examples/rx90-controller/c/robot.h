/* The simulated robot of the C example (not the controller: that is generated, see
 * ../generated/c/RX90_ctc_controller.h). No allocation. */
#ifndef RX90_ROBOT_H
#define RX90_ROBOT_H

#include "../generated/c/RX90_ctc_controller.h"

/* The robot's joint accelerations under torque (the generated direct dynamic model), its
 * parameters those of the controller module (exact parameters). Returns the model's status: 0,
 * or 1 when a denominator of the model (an articulated inertia) is zero, qdp being then NaN. */
int rx90_acceleration(const RX90_ctc_params *p, const RX90_ctc_state *s, const double torque[RX90_CTC_N],
                       double qdp[RX90_CTC_N]);

#endif
