#pragma once
/// @file notation.hpp
/// Frames and naming used throughout acsroute (comment-only header; see also README.md).
///
/// Frames
///   I  inertial, origin at the Earth's centre Io (paper: IF, O_a Y1 Y2 Y3).
///   E  Earth-fixed, Greenwich (paper: GF, O_a Z1 Z2 Z3); rotates about I's third axis.
///   B  spacecraft body, principal axes, origin at the centre of mass (paper: BF).
///   C  camera: x along the boresight, y antiparallel to the required image velocity (paper: CF).
///   R  reference, the desired camera attitude (paper: RF), basis e1, e2, e3 of eq. (4).
///   D  desired body frame: the body attitude that puts the camera on R, R_ID = R_IR R_CB
///      (the paper's D = R_BI is the actual body's; A = R_BD is the attitude error of sec. 3.2,
///      A = G F G^T with F = R_CR, G = R_BC).
///   T  the target point on the route (a point, not a frame); S the satellite's centre of mass.
///
/// Names (Drake's monogram notation)
///   R_XY    rotation matrix re-expressing Y components in X: v_X = R_XY * v_Y.
///           The paper's matrices map once: N = R_IE, B = R_RI, D = R_BI, F = R_CR, G = R_BC.
///   q_XY    unit quaternion of R_XY (Eigen storage x,y,z,w inside; JSON and CSV write w,x,y,z,
///           converted only in io).
///   p_PQ_F  position from point P to point Q, expressed in F (p_IoS_I, p_EoT_E, p_ST_I).
///   v_PQ_F  time derivative of p_PQ taken in frame P's natural frame (v_IoS_I: inertial velocity).
///   w_XY_F  angular velocity of Y relative to X, expressed in F (w_IR_R: reference rate, the
///           paper's Omega_ref; w_IE_I: Earth rotation, the paper's Omega_E).
///
/// Units: SI inside (m, s, rad, kg, N m, N m s). Degrees only at the user boundary (_deg keys).
