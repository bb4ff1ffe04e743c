{ trajectory: the desired 4-3-4 path (Fig. 4; firmware/trajectory.py), each segment's
  polynomial in Horner's form from coefficients solved on the host (unit params). }
unit trajectory;

interface

uses reals, params;

var
  qd1, qd1_dot, qd1_ddot: real;    { joint 1's desired angle, speed, acceleration }
  qd2, qd2_dot, qd2_ddot: real;
  sample: longint;                 { the timer's count as this step read it }

procedure desired;

implementation

uses board;

procedure joint(j, seg: integer; tau: real; var q, q_dot, q_ddot: real);
begin
  q := (((pos_coef[j, seg, 4] * tau + pos_coef[j, seg, 3]) * tau + pos_coef[j, seg, 2]) * tau
        + pos_coef[j, seg, 1]) * tau + pos_coef[j, seg, 0];
  q_dot := ((vel_coef[j, seg, 4] * tau + vel_coef[j, seg, 3]) * tau + vel_coef[j, seg, 2]) * tau
           + vel_coef[j, seg, 1];
  q_ddot := (acc_coef[j, seg, 4] * tau + acc_coef[j, seg, 3]) * tau + acc_coef[j, seg, 2]
end;

procedure desired;
var
  t, tc, tau: real;
  seg: integer;
begin
  sample := tick;
  t := itor(sample) * period;
  if t < t_end then tc := t else tc := t_end;     { held at the set-down after the end }
  if tc < knot[1] then seg := 0
  else if tc < knot[2] then seg := 1
  else seg := 2;
  tau := tc - knot[seg];
  joint(1, seg, tau, qd1, qd1_dot, qd1_ddot);
  joint(2, seg, tau, qd2, qd2_dot, qd2_ddot)
end;

end.
