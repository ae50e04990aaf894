/*
 * hil_board.h - what the HIL image needs of the mps2-an386 board: CMSDK UART0
 * (0x40004000) driven by its RX and TX interrupts through two byte rings, the
 * CMSDK APB watchdog (0x40008000, WDOGCLK = the 25 MHz core clock; its first
 * expiry raises the NMI, whose handler records the cause and requests a
 * system reset), the SysTick period and the boot record kept in the last
 * 256 bytes of the data SRAM, outside every section of the image.
 */
#ifndef SLOSH_MCU_HIL_BOARD_H
#define SLOSH_MCU_HIL_BOARD_H

#include <stddef.h>
#include <stdint.h>

#include "slosh/slosh_byte_ring.h"
#include "slosh/slosh_hil_status.h"
#include "slosh/slosh_watchdog.h"

#define HIL_CORE_HZ 25000000u
#define HIL_TICK_HZ 1000u
#define HIL_WATCHDOG_US 500000u /* a loop that completes no tick for 500 ms is restarted (QEMU on a loaded
                                   host can pause its virtual CPU for ~100 ms while its clock runs on) */

/* Bytes the UART takes per period at most: 96, above the 92.16 that 921 600
 * baud brings in a millisecond, so a real board's line never meets the bound.
 * QEMU's UART has no line rate: it hands over what its host sent as fast as
 * the core reads (up to 84 bytes in a period seen, 46 typical), so a backlog
 * (a delayed host's frames sent at once) would otherwise be taken, an
 * interrupt per byte, and parsed beside a tick. 192 let the fixed image's
 * moving tick overrun once in such a backlog. */
#define HIL_RX_BYTES_PER_PERIOD SLOSH_HIL_RX_BYTES_PER_PERIOD /* 96 */

extern slosh_byte_ring hil_rx, hil_tx;

/* This boot's record (boots, cause): valid after hil_board_init. */
const slosh_boot_record *hil_boot(void);

/* UART0 (CTRL = 3: TX and RX enabled, plus their interrupts), the rings,
 * the watchdog and the NVIC lines; returns this boot's cause. */
slosh_boot_cause hil_board_init(void);

/* Ends a period's receive budget and starts the next (from the SysTick
 * handler, whose priority is the UART's, so that after a stall of several
 * periods a real UART at full line rate is still read). */
void hil_uart_rx_period(void);
/* The bytes the UART took in the last whole period, the most in any period,
 * the periods whose budget ran out and the bytes the UART itself lost (its
 * receive buffer overran before it was read). */
void hil_uart_rx_stats(uint32_t *last_period, uint32_t *worst, uint32_t *paced, uint32_t *lost);

/* Starts sending what the TX ring holds if the UART is idle. */
void hil_uart_kick_tx(void);

/* Queues a whole frame for sending; 0 (nothing queued) when it does not fit. */
int hil_uart_send(const uint8_t *bytes, size_t n);

/* Waits until the TX ring is empty or `spins` polls passed. */
void hil_uart_flush(uint32_t spins);

/* Restarts the watchdog's count (once per completed tick). */
void hil_watchdog_kick(void);

/* SysTick at HIL_TICK_HZ: SYST_RVR and the current count (counts down from RVR). */
uint32_t hil_systick_reload(void);
uint32_t hil_systick_value(void);
void hil_systick_start(void);

#endif /* SLOSH_MCU_HIL_BOARD_H */
