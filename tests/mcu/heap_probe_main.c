/* heap_probe_main.c - an image that does use malloc and printf, built only
 * so that a test can show check_image.sh rejects such an image. */
#include <stdio.h>
#include <stdlib.h>

void SysTick_Handler(void) {}

int main(void)
{
    char *p = malloc(16);
    printf("%p\n", (void *)p);
    free(p);
    return 0;
}
