set terminal pngcairo noenhanced size 960,540
set output out
set style data histograms
set style histogram rowstacked
set style fill solid 0.85 border -1
set boxwidth 0.6
set key outside right top
set grid ytics
set xtics rotate by -20
set ylabel 'squared RMSE against the truth (x 1e-3), linear RGB'
set title 'error budget: each source alone, stacked in quadrature; dots: the measured total'
plot 'budget.dat' using 2:xtic(1) title 'PCA truncation', '' using 3 title 'texel resolution', '' using 4 title 'direction sampling', '' using 5 title 'proxy approximation', '' using 6 title 'bake noise', '' using 7 title 'truth noise', '' using 0:8 with points pt 7 ps 2 lc rgb 'black' title 'measured total'
