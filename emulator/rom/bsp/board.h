/* board.h: the smc68k board's memory map for C and assembly (crt0.S includes it).
 *
 * The same map as emulator/rom/memory_map.py (tests/test_image.py holds the two equal):
 * 64 KiB EPROM at 0, 64 KiB static RAM above it (the stack at its top), the I/O page at
 * 0xFFF000: two 16-bit encoder counters, two 12-bit D/A registers, the sample timer (level 6,
 * vector 64) and the fault LED.
 */
#ifndef SMC68K_BOARD_H
#define SMC68K_BOARD_H

#define EPROM_BASE      0x000000
#define EPROM_BYTES     0x10000
#define RAM_BASE        0x010000
#define RAM_BYTES       0x10000
#define STACK_TOP       0x020000    /* the initial SSP: the stack grows down from RAM's top */

#define ENC1_ADDR       0xFFF000    /* 16-bit, read: joint 1's quadrature counter (latched at the tick) */
#define ENC2_ADDR       0xFFF002    /* 16-bit, read: joint 2's counter */
#define DAC1_ADDR       0xFFF010    /* 16-bit, write: joint 1's D/A code, right-justified */
#define DAC2_ADDR       0xFFF012    /* 16-bit, write: joint 2's D/A code */
#define TIMER_TCR_ADDR  0xFFF020    /* byte: bit 0 starts the sample timer */
#define TIMER_TSR_ADDR  0xFFF021    /* byte: bit 0 a tick is pending; writing 1 clears it */
#define TIMER_TPR_ADDR  0xFFF024    /* 32-bit: the period in CPU clocks */
#define TIMER_TCNT_ADDR 0xFFF028    /* 32-bit, read: ticks since the timer started */
#define LED_ADDR        0xFFF030    /* byte, write: the fault display; the board then stops */

#define ENC_BITS        16
#define DAC_BITS        12
#define DAC_MID         2048        /* the code of 0 V (offset binary) */
#define DAC_MAX         4095

#define TIMER_LEVEL     6
#define TIMER_VECTOR    64

/* the MC68000's exception vectors below the interrupts */
#define VEC_BUS_ERROR           2
#define VEC_ADDRESS_ERROR       3
#define VEC_ILLEGAL_INSTRUCTION 4
#define VEC_ZERO_DIVIDE         5
#define VEC_CHK                 6
#define VEC_TRAPV               7
#define VEC_PRIVILEGE_VIOLATION 8
#define VEC_TRACE               9
#define VEC_LINE_A              10
#define VEC_LINE_F              11
#define VEC_UNINITIALISED_INTERRUPT 15
#define VEC_SPURIOUS_INTERRUPT  24

/* The sample period crt0.S programs: 15 ms at 8 MHz, the board's (BoardConfig.budget_cycles).
 * The board model refuses another value, so build with -DSAMPLE_PERIOD_CLOCKS=... for a
 * board run at another period or clock. */
#ifndef SAMPLE_PERIOD_CLOCKS
#define SAMPLE_PERIOD_CLOCKS 120000
#endif

#ifndef __ASSEMBLER__
#include <stdint.h>

#define BOARD_REG8(a)   (*(volatile uint8_t *)(a))
#define BOARD_REG16(a)  (*(volatile uint16_t *)(a))
#define BOARD_REG32(a)  (*(volatile uint32_t *)(a))

#define ENC1        BOARD_REG16(ENC1_ADDR)
#define ENC2        BOARD_REG16(ENC2_ADDR)
#define DAC1        BOARD_REG16(DAC1_ADDR)
#define DAC2        BOARD_REG16(DAC2_ADDR)
#define TIMER_TCR   BOARD_REG8(TIMER_TCR_ADDR)
#define TIMER_TSR   BOARD_REG8(TIMER_TSR_ADDR)
#define TIMER_TPR   BOARD_REG32(TIMER_TPR_ADDR)
#define TIMER_TCNT  BOARD_REG32(TIMER_TCNT_ADDR)
#define LED         BOARD_REG8(LED_ADDR)

/* What the image provides: crt0.S calls board_init() (optional) once after .data and .bss
 * are set up, and timer_handler() on every tick, the timer's flag already cleared and the
 * C call-clobbered registers (D0-D1/A0-A1) saved. */
void board_init(void);
void timer_handler(void);
#endif

#endif
