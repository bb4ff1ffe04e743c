{ reals (single): the controller's REAL as Free Pascal's own single (IEEE-754 binary32),
  computed by its run-time library's soft float (-CfSOFT: float32_add, float32_mul, ...).

  The 68000 runtime has no sine: sincos is built from the format's own operations as
  firmware/runtime/mathlib.py builds it for the traced law (quadrant by 2/pi, Cody-Waite
  reduction with pi/2 = P1 + P2 + P3, Taylor polynomials to r^9 and r^10), so both
  compute the same values operation for operation. }
unit reals;

interface

uses trigconst;

type
  real = single;

{ |x| (FPC takes abs of a single through its float64 routine) }
function fabs(x: real): real; inline;
{ the REAL nearest to i }
function itor(i: longint): real; inline;
{ x truncated toward zero }
function rtoi(x: real): longint; inline;
{ sin x and cos x }
procedure sincos(x: real; var s, c: real);
{ what the runtime needs before the first sample: the exceptions the RTL's start-up
  masks (underflow, inexact, denormal), so that an inexact result is no run-time error }
procedure init_reals;

implementation

function fabs(x: real): real; begin fabs := abs(x) end;
function itor(i: longint): real; begin itor := i end;
function rtoi(x: real): longint; begin rtoi := trunc(x) end;

procedure sincos(x: real; var s, c: real);
var
  kx, kf, r, z, sin_r, cos_r: real;
  k, quadrant: longint;
begin
  kx := x * two_over_pi;
  if kx < zero then
    k := rtoi(kx + minus_half)           { the nearest quadrant, ties away from 0 }
  else
    k := rtoi(kx + plus_half);
  kf := itor(k);
  r := ((x - kf * p1) - kf * p2) - kf * p3;
  z := r * r;
  sin_r := r + (r * z) * (((s_coef[3] * z + s_coef[2]) * z + s_coef[1]) * z + s_coef[0]);
  cos_r := one + z * ((((c_coef[4] * z + c_coef[3]) * z + c_coef[2]) * z + c_coef[1]) * z
                      + c_coef[0]);
  quadrant := k and 3;
  if quadrant and 1 <> 0 then            { quadrants 1, 3: sin and cos swap }
    begin s := cos_r; c := sin_r end
  else
    begin s := sin_r; c := cos_r end;
  if quadrant and 2 <> 0 then s := -s;         { quadrants 2, 3: sin negative }
  if (quadrant + 1) and 2 <> 0 then c := -c;   { quadrants 1, 2: cos negative }
end;

procedure init_reals;
begin
  softfloat_exception_mask := [float_flag_underflow, float_flag_inexact, float_flag_denormal];
end;

end.
