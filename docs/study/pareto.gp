set terminal pngcairo noenhanced size 900,560
set output out
set logscale x
set xlabel 'CPU oracle render time (ms, median)'
set ylabel 'RMSE against the ground truth'
set title 'turf study: error against time'
set key outside right
set grid
plot 'pareto.dat' index 0 with points pt 7 ps 0.8 lc 1 title 'flat_top', 'pareto.dat' index 1 with lines lc 1 title 'flat_top front', 'pareto.dat' index 2 with points pt 7 ps 0.8 lc 2 title 'crest', 'pareto.dat' index 3 with lines lc 2 title 'crest front', 'pareto.dat' index 4 with points pt 7 ps 0.8 lc 3 title 'occluders', 'pareto.dat' index 5 with lines lc 3 title 'occluders front'
