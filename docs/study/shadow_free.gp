set terminal pngcairo noenhanced size 900,560
set output out
set logscale x
set datafile separator ','
set xlabel 'luma coefficients (log scale)'
set ylabel 'RMSE'
set key right center box opaque
set xrange [1:256]
set grid
set title 'shadowed against shadow-free BTF: error against coefficients'
plot 'shadow_free.csv' every ::1 using 1:2 with lines lw 2 title 'shadowed, against its own images', 'shadow_free.csv' every ::1 using 1:3 with lines lw 2 title 'shadow-free, against its own images', 'shadow_free_truth.dat' index 0 using 1:2 with linespoints pt 7 title 'shadowed, against the truth (flat_top)', 'shadow_free_truth.dat' index 1 using 1:2 with linespoints pt 5 title 'shadow-free + run-time shadows, against the truth (flat_top)'
