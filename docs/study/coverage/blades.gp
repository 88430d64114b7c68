set terminal pngcairo noenhanced size 900,560
set output out
set logscale xy
set datafile separator ','
set xlabel 'blades per tile (log scale)'
set ylabel 'seconds per frame (log scale)'
set key top left
set grid
set title 'render time against blade count (flat_top)'
plot 'blades.csv' every ::1 using 1:($2/1000) with linespoints pt 7 title 'turf, CPU oracle (median)', 'blades.csv' every ::1 using 1:($3 > 0 ? $3/1000 : 1/0) with linespoints pt 5 title 'turf, GL (median)', 'blades.csv' every ::1 using 1:($4+$5) with linespoints pt 9 title 'ground truth (plant + trace, one run)'
