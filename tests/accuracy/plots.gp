# Plots of the accuracy benchmark (docs/accuracy.md). Usage:
#   gnuplot -e "dat='build/accuracy'; out='docs'" tests/accuracy/plots.gp
set terminal svg size 900,520 font "sans,11"
set key outside right top
set grid

set output out.'/accuracy_speed.svg'
set title "Worst speed error after settling, P 18, Ts 0.1 s, theta_e 1 deg (4 patterns)"
set logscale xy
set xlabel "wheel speed, rpm"
set ylabel "worst |error|, rpm"
set format y "10^{%L}"
set yrange [1e-5:100]
plot dat.'/accuracy_speed.dat' u 1:3 w l lw 2 dt 2 lc rgb "#999999" t "eq 30 bound (w_M,1CNT + w_e)", \
     '' u 1:2 w l lw 2 dt 3 lc rgb "#000000" t "ideal-tacho bound, W = 4", \
     '' u 1:4 w lp pt 1 t "M raw", \
     '' u 1:5 w lp pt 2 t "M + MA W=4", \
     '' u 1:6 w lp pt 3 t "M + eq-32 window", \
     '' u 1:7 w lp pt 4 t "M + true pattern (counts only)", \
     '' u 1:8 w lp pt 7 lw 2 t "calibrated W=4", \
     '' u 1:9 w lp pt 6 t "T (one revolution)", \
     '' u 1:10 w lp pt 8 t "M/T W=4"

set output out.'/accuracy_step.svg'
set title "Step 40 -> 33.33 rpm at 200 rpm/s, P 18, Ts 0.1 s, theta_e 1 deg"
unset logscale
set format y "%g"
set yrange [25:45]
set xrange [0:30]
set xlabel "samples after the start of the ramp"
set ylabel "estimate, rpm"
plot dat.'/accuracy_step.dat' u 1:2 w l lw 3 lc rgb "#cccccc" t "true speed", \
     '' u 1:(100.0/3+1.852) w l dt 2 lc rgb "#999999" t "+- w_M,1CNT/18", \
     '' u 1:(100.0/3-1.852) w l dt 2 lc rgb "#999999" notitle, \
     '' u 1:4 w lp pt 2 t "M + MA W=4", \
     '' u 1:5 w lp pt 3 t "M + eq-32 window (18)", \
     '' u 1:7 w lp pt 7 lw 2 t "calibrated W=4", \
     '' u 1:11 w lp pt 5 t "calibrated W=2", \
     '' u 1:8 w lp pt 6 t "T (one revolution)"
