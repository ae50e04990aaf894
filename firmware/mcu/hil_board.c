/* hil_board.c - UART0 with interrupt-driven rings, watchdog, SysTick, boot record (see header). */
#include "hil_board.h"

#define REG(a) (*(volatile uint32_t *)(a))

#define UART0 0x40004000u
#define UART_DATA REG(UART0 + 0x000u)
#define UART_STATE REG(UART0 + 0x004u) /* bit 0 TX full, bit 1 RX full */
#define UART_CTRL REG(UART0 + 0x008u)  /* bit 0 TX enable, 1 RX enable, 2 TX int, 3 RX int */
#define UART_INTCLEAR REG(UART0 + 0x00Cu)
#define UART_BAUDDIV REG(UART0 + 0x010u)
#define UART_TX_FULL 1u
#define UART_RX_FULL 2u
#define UART_RX_OVERRUN 8u /* STATE bit 3, write one to clear */

#define WDOG 0x40008000u
#define WDOG_LOAD REG(WDOG + 0x000u)
#define WDOG_CONTROL REG(WDOG + 0x008u) /* bit 0 INTEN, bit 1 RESEN */
#define WDOG_INTCLR REG(WDOG + 0x00Cu)
#define WDOG_LOCK REG(WDOG + 0xC00u)
#define WDOG_UNLOCK_KEY 0x1ACCE551u

#define NVIC_ISER0 REG(0xE000E100u)
#define SCB_AIRCR REG(0xE000ED0Cu)
#define SYST_CSR REG(0xE000E010u)
#define SYST_RVR REG(0xE000E014u)
#define SYST_CVR REG(0xE000E018u)

#define IRQ_UART0_RX 0u
#define IRQ_UART0_TX 1u
#define HIL_BAUD 921600u

/* The last 256 bytes of the 4 MB data SRAM: no section of the image reaches
 * there (mps2_an386.ld), and QEMU's reset reloads only the image's sections. */
#define BOOT_RECORD ((slosh_boot_record *)0x203FFF00u)

static uint8_t rx_storage[1024], tx_storage[4096];
slosh_byte_ring hil_rx, hil_tx;
static volatile int tx_busy;
static volatile uint32_t rx_budget = HIL_RX_BYTES_PER_PERIOD; /* bytes the UART may still take this period */
static volatile uint32_t rx_last_period, rx_worst, rx_paced, rx_lost; /* hil_uart_rx_stats */

const slosh_boot_record *hil_boot(void) { return BOOT_RECORD; }

static void irq_disable(void) { __asm volatile("cpsid i" ::: "memory"); }
static void irq_enable(void) { __asm volatile("cpsie i" ::: "memory"); }

/* Writes the next byte if the transmitter is free; with interrupts masked or from the TX handler. */
static void tx_next(void)
{
    uint8_t b;
    if ((UART_STATE & UART_TX_FULL) == 0u && slosh_byte_ring_take(&hil_tx, &b)) {
        tx_busy = 1;
        UART_DATA = b;
    } else if (slosh_byte_ring_count(&hil_tx) == 0u) {
        tx_busy = 0;
    }
}

/* Takes received bytes while the period's budget lasts; from the RX or the
 * SysTick handler (one priority: neither preempts the other) or with
 * interrupts masked. A byte the UART lost before it was read (its receive
 * buffer overran) is counted and the flag cleared. */
static void rx_take(void)
{
    if (UART_STATE & UART_RX_OVERRUN) {
        rx_lost++;
        UART_STATE = UART_RX_OVERRUN; /* write one to clear */
    }
    while ((UART_STATE & UART_RX_FULL) && rx_budget > 0u) {
        (void)slosh_byte_ring_put(&hil_rx, (uint8_t)UART_DATA);
        rx_budget--;
    }
    /* Budget spent: the byte stays in the data register and the link holds
     * the rest until the next period. */
    if (rx_budget == 0u) UART_CTRL &= ~8u;
}

void UART0_RX_Handler(void)
{
    UART_INTCLEAR = 2u;
    rx_take();
}

void hil_uart_rx_period(void)
{
    const uint32_t taken = HIL_RX_BYTES_PER_PERIOD - rx_budget;
    rx_last_period = taken;
    if (taken > rx_worst) rx_worst = taken;
    if (rx_budget == 0u) rx_paced++;
    rx_budget = HIL_RX_BYTES_PER_PERIOD;
    UART_CTRL |= 8u;
    /* A byte that waited while the interrupt was off raises none by itself
     * (the UART flags arrivals only): take it here; reading it lets the
     * next one in, whose arrival interrupts as usual. */
    rx_take();
}

void hil_uart_rx_stats(uint32_t *last_period, uint32_t *worst, uint32_t *paced, uint32_t *lost)
{
    irq_disable();
    *last_period = rx_last_period;
    *worst = rx_worst;
    *paced = rx_paced;
    *lost = rx_lost;
    irq_enable();
}

void UART0_TX_Handler(void)
{
    UART_INTCLEAR = 1u;
    tx_next();
}

void NMI_Handler(void)
{
    /* The watchdog's first expiry: the loop has stalled. Record it, restart. */
    slosh_boot_record_arm(BOOT_RECORD, SLOSH_BOOT_WATCHDOG);
    __asm volatile("dsb" ::: "memory");
    SCB_AIRCR = 0x05FA0004u; /* VECTKEY | SYSRESETREQ */
    __asm volatile("dsb" ::: "memory");
    for (;;) {
    }
}

slosh_boot_cause hil_board_init(void)
{
    const slosh_boot_cause cause = slosh_boot_record_start(BOOT_RECORD);
    (void)slosh_byte_ring_init(&hil_rx, rx_storage, sizeof rx_storage);
    (void)slosh_byte_ring_init(&hil_tx, tx_storage, sizeof tx_storage);
    tx_busy = 0;
    UART_BAUDDIV = HIL_CORE_HZ / HIL_BAUD; /* 27: a real board's 921 600 baud; QEMU ignores the rate */
    UART_CTRL = 3u | 4u | 8u;              /* TX, RX, and both interrupts */
    NVIC_ISER0 = (1u << IRQ_UART0_RX) | (1u << IRQ_UART0_TX);
    uint32_t load = 0;
    if (slosh_watchdog_load(HIL_CORE_HZ, HIL_WATCHDOG_US, &load) == SLOSH_OK) {
        WDOG_LOCK = WDOG_UNLOCK_KEY;
        WDOG_LOAD = load;
        WDOG_CONTROL = 1u | 2u; /* interrupt (NMI) on the first expiry, reset output on the second */
        WDOG_LOCK = 0u;
    }
    return cause;
}

void hil_uart_kick_tx(void)
{
    irq_disable();
    if (!tx_busy) tx_next();
    irq_enable();
}

int hil_uart_send(const uint8_t *bytes, size_t n)
{
    irq_disable();
    const int ok = slosh_byte_ring_put_all(&hil_tx, bytes, n);
    irq_enable();
    hil_uart_kick_tx();
    return ok;
}

void hil_uart_flush(uint32_t spins)
{
    while (slosh_byte_ring_count(&hil_tx) > 0u && spins-- > 0u) hil_uart_kick_tx();
}

void hil_watchdog_kick(void)
{
    WDOG_LOCK = WDOG_UNLOCK_KEY;
    WDOG_INTCLR = 1u; /* clears the interrupt and reloads the count */
    WDOG_LOCK = 0u;
}

uint32_t hil_systick_reload(void) { return SYST_RVR; }
uint32_t hil_systick_value(void) { return SYST_CVR; }

void hil_systick_start(void)
{
    SYST_RVR = HIL_CORE_HZ / HIL_TICK_HZ - 1u;
    SYST_CVR = 0;
    SYST_CSR = 7u; /* processor clock, interrupt, enable */
}
