/*
 * Loops of known length for checking the instruction count of the bench harness
 * (bench_cm3.c, tools/bench/cm3-count.sh). Each executes exactly
 *   bench_calib_loop2: movw + 1000 x (subs, bne) + bx lr           = 2002 instructions
 *   bench_calib_loop3: movw + 1000 x (adds, subs, bne) + bx lr     = 3002 instructions
 * (every instruction counts once, taken branch or not), so against the empty function (bx lr,
 * 1 instruction) the harness must report 2001 and 3001 instructions per call.
 */
	.syntax	unified
	.thumb
	.text

	.globl	bench_calib_loop2
	.type	bench_calib_loop2, %function
	.thumb_func
	.align	2
bench_calib_loop2:
	movw	r0, #1000
1:	subs	r0, r0, #1
	bne	1b
	bx	lr
	.size	bench_calib_loop2, . - bench_calib_loop2

	.globl	bench_calib_loop3
	.type	bench_calib_loop3, %function
	.thumb_func
	.align	2
bench_calib_loop3:
	movw	r0, #1000
1:	adds	r1, r1, #1
	subs	r0, r0, #1
	bne	1b
	bx	lr
	.size	bench_calib_loop3, . - bench_calib_loop3
