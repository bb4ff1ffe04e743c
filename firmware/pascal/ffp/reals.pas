{ reals (FFP): the controller's REAL as Motorola Fast Floating Point, on the project's
  runtime (firmware/runtime/ffp) through its Pascal entries (emulator/costs/pascal/
  ffp_entries.s, the ones the --code pascal profile prices).

  A REAL is one 32-bit FFP word.  Its operators call the entries: the REAL arguments
  pushed left to right, the result in D0, the caller pops them.  FPC's default
  convention on the 68000 pushes left to right but has the callee pop, so the entries
  are declared cdecl (the caller pops) with their parameters in reverse: cdecl pushes
  the last parameter first, so the first operand goes on the stack first, as the
  entries take it. }
unit reals;

interface

type
  real = record
    w: longword;          { bits 31..8 mantissa, 7 sign, 6..0 exponent excess 64 }
  end;

function pas_ffp_add(b, a: real): real; cdecl; external name 'pas_ffp_add';
function pas_ffp_sub(b, a: real): real; cdecl; external name 'pas_ffp_sub';
function pas_ffp_mul(b, a: real): real; cdecl; external name 'pas_ffp_mul';
function pas_ffp_div(b, a: real): real; cdecl; external name 'pas_ffp_div';
function pas_ffp_cmp(b, a: real): longint; cdecl; external name 'pas_ffp_cmp';
function pas_ffp_neg(a: real): real; cdecl; external name 'pas_ffp_neg';
function pas_ffp_abs(a: real): real; cdecl; external name 'pas_ffp_abs';
function pas_ffp_from_int(i: longint): real; cdecl; external name 'pas_ffp_from_int';
function pas_ffp_to_int(a: real): longint; cdecl; external name 'pas_ffp_to_int';
procedure pas_ffp_sincos(var c, s: real; x: real); cdecl; external name 'pas_ffp_sincos';

operator + (a, b: real) r: real; inline;
operator - (a, b: real) r: real; inline;
operator * (a, b: real) r: real; inline;
operator / (a, b: real) r: real; inline;
operator - (a: real) r: real; inline;
operator < (a, b: real) r: boolean; inline;

{ |x| }
function fabs(x: real): real; inline;
{ the REAL nearest to i }
function itor(i: longint): real; inline;
{ x truncated toward zero }
function rtoi(x: real): longint; inline;
{ sin x and cos x, one call of the runtime's SINCOS }
procedure sincos(x: real; var s, c: real); inline;
{ what the runtime needs before the first sample: nothing for FFP }
procedure init_reals; inline;

implementation

operator + (a, b: real) r: real; begin r := pas_ffp_add(b, a) end;
operator - (a, b: real) r: real; begin r := pas_ffp_sub(b, a) end;
operator * (a, b: real) r: real; begin r := pas_ffp_mul(b, a) end;
operator / (a, b: real) r: real; begin r := pas_ffp_div(b, a) end;
operator - (a: real) r: real; begin r := pas_ffp_neg(a) end;
operator < (a, b: real) r: boolean; begin r := pas_ffp_cmp(b, a) < 0 end;

function fabs(x: real): real; begin fabs := pas_ffp_abs(x) end;
function itor(i: longint): real; begin itor := pas_ffp_from_int(i) end;
function rtoi(x: real): longint; begin rtoi := pas_ffp_to_int(x) end;
procedure sincos(x: real; var s, c: real); begin pas_ffp_sincos(c, s, x) end;
procedure init_reals; begin end;

end.
