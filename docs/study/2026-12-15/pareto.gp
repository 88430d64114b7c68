set terminal pngcairo noenhanced size 900,560
set output out
set logscale x
set xlabel 'CPU oracle render time (ms, median, log scale)'
set ylabel 'RMSE against the ground truth'
set title 'turf study: error against time (one point per study row; line: the Pareto front)'
set key top right box title 'scene'
set grid
plot 'pareto.dat' index 0 with points pt 7 ps 0.8 lc 1 title 'flat_top', 'pareto.dat' index 1 with lines lc 1 title 'flat_top, Pareto front', 'pareto.dat' index 2 with points pt 7 ps 0.8 lc 2 title 'crest', 'pareto.dat' index 3 with lines lc 2 title 'crest, Pareto front', 'pareto.dat' index 4 with points pt 7 ps 0.8 lc 3 title 'occluders', 'pareto.dat' index 5 with lines lc 3 title 'occluders, Pareto front', 'pareto.dat' index 6 with points pt 7 ps 0.8 lc 4 title 'walking_height', 'pareto.dat' index 7 with lines lc 4 title 'walking_height, Pareto front', 'pareto.dat' index 8 with points pt 7 ps 0.8 lc 5 title 'hillside_low_sun', 'pareto.dat' index 9 with lines lc 5 title 'hillside_low_sun, Pareto front', 'pareto.dat' index 10 with points pt 7 ps 0.8 lc 6 title 'ball_close_up', 'pareto.dat' index 11 with lines lc 6 title 'ball_close_up, Pareto front'
