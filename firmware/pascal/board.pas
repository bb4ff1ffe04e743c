{ board: the smc68k board's ports (emulator/rom/bsp/board.h, emulator/rom/memory_map.py). }
unit board;

interface

const
  ENC1_ADDR = $FFF000;      { 16-bit counters, latched at the tick }
  ENC2_ADDR = $FFF002;
  DAC1_ADDR = $FFF010;      { 12-bit D/A codes, right-justified, offset binary }
  DAC2_ADDR = $FFF012;
  TIMER_TCNT_ADDR = $FFF028;  { 32-bit: ticks since the timer started, the sample's number }

{ joint j's encoder counter (j = 1, 2) }
function encoder(j: integer): word; inline;
{ the sample's number }
function tick: longint; inline;
{ joint j's D/A register }
procedure write_dac(j: integer; code: word); inline;

implementation

function encoder(j: integer): word;
begin
  if j = 1 then encoder := pword(ENC1_ADDR)^ else encoder := pword(ENC2_ADDR)^
end;

function tick: longint;
begin
  tick := plongint(TIMER_TCNT_ADDR)^
end;

procedure write_dac(j: integer; code: word);
begin
  if j = 1 then pword(DAC1_ADDR)^ := code else pword(DAC2_ADDR)^ := code
end;

end.
