# shipauto calc plan --figure: tests/data/scenarios/type3_head_on.yaml
set terminal pngcairo size 1000,800 noenhanced font 'Sans,10'
set output 'plan_type3.png'
set datafile separator ','
set title 'head-on target, type 3 return - plan: type 3 (hold 360 s, 6 iterations), K_b = 330 deg, min L = 1857 m (L_d = 1852 m)'
set xlabel 'x, m east'
set ylabel 'y, m north'
set size ratio -1
set clip two
set xrange [-11628.88093:14121.65358]
set yrange [-6233.633462:13574.47001]
set grid
set key outside below
$track << EOD
0,-7434.083654
0,14774.9202
EOD
$ttrack0 << EOD
-1.809405873e-12,14774.9202
9.104126752e-13,-7434.083654
EOD
$events << EOD
2500,2700,t_bn=360 s
2424.93911,3069.753586,t_bk=411 s
112.4686634,7060.617669,t_kn=1026 s
-7.227351324,7418.41164,t_kk=1077 s
EOD
$minl << EOD
1792.470506,4150.773376
5.308843874e-13,3665
EOD
$start << EOD
2500,0
0,8000
EOD
plot 'plan_type3.csv' skip 1 using 2:3 with lines lw 2 lc rgb '#1f77b4' title 'own ship (simulated)', \
     'plan_type3.csv' skip 1 using 8:9 with lines lw 1.5 lc rgb '#d62728' title 'target T1', \
     $track using 1:2 with lines dt 2 lw 1.5 lc rgb 'gray20' title 'programmed track, K0 = 0 deg', \
     $ttrack0 using 1:2 with lines dt 3 lw 1 lc rgb '#d62728' title 'programmed track of T1', \
     $start using 1:2 with points pt 7 ps 1.2 lc rgb 'black' title 'positions at t = 0', \
     $events using 1:2 with points pt 6 ps 1.5 lc rgb '#1f77b4' notitle, \
     $events using 1:2:3 with labels left offset 1,0.6 notitle, \
     $minl using 1:2 with linespoints dt 4 pt 2 lc rgb 'black' title 'closest approach 1857 m at t = 578 s'
