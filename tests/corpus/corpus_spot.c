/*
 * Spot values: exact point coordinates, residuals, camera masks, fourth
 * words and analog raw + physical values at given frames, for files of
 * every encoding (DEC int/real, SGI int/real, Intel int/real), 16-bit
 * analog (sample_07), DATA_START > 127 and a 186-block parameter section
 * (sample_33), data at a relocated start (sample_08 TESTDPI, sample_13
 * Dance1), a file without parameters (sample_20), a file name with spaces
 * (sample_35), and the header-vs-parameter cases of sample_06/24/27.
 *
 * Every number was computed by the independent Python decoder (not
 * committed) straight from the file bytes, following c3d.org as digested
 * in shared/spec/C3D-FORMAT.md:
 *   integer file: coordinate = int16 * POINT:SCALE (in double);
 *   residual = (word4 & 0xFF) * |POINT:SCALE|; camera mask = bits 8..14 of
 *   word4; word4 < 0 => invalid (NaN coordinates, residual -1, mask 0);
 *   float file: word4 is a float holding that int16 value (truncated to an
 *   integer, 16-bit pattern), coordinates are the stored floats;
 *   DEC floats: word-swapped, /4;
 *   analog physical = (raw - OFFSET) * SCALE * GEN_SCALE in double, with
 *   OFFSET/SCALE/GEN_SCALE as decoded from the parameters (OFFSET 0 when
 *   ANALOG:OFFSET is absent, as in MACsample which has ANALOG:OFFSETS).
 * Frame and sample numbers below are 0-based indices into the arrays.
 * Files and layouts as pinned in corpus_table.c (kyowadengyo: 11 points;
 * Dance1: data at header block 13).
 */
#include "corpus.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct point_spot {
    const char *file;
    uint32_t frame, point;
    double x, y, z, residual;
    unsigned mask;
    double word4;
} point_spot;

static const point_spot point_spots[] = {
    {"sample_01/Eb015vi.c3d", 0, 0, 248.58334074169397, 226.83334009349346, 37.41666778177023,
     1.3333333730697632, 62, 15888.0},
    {"sample_01/Eb015vi.c3d", 0, 25, -18.000000536441803, 183.16667212545872, 947.4166949018836,
     2.083333395421505, 53, 13593.0},
    {"sample_01/Eb015vi.c3d", 0, 3, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_01/Eb015vi.c3d", 225, 0, 231.5833402350545, 820.9166911318898, 37.41666778177023,
     1.7500000521540642, 30, 7701.0},
    {"sample_01/Eb015vi.c3d", 225, 25, 22.916667349636555, 1038.8333642929792, 942.7500280961394,
     0.833333358168602, 45, 11530.0},
    {"sample_01/Eb015vi.c3d", 449, 0, 324.5833430066705, 2248.0000669956207, 33.75000100582838,
     1.1666667014360428, 38, 9742.0},
    {"sample_01/Eb015vi.c3d", 449, 24, 106.33333650231361, 2125.8333966881037, 936.5833612456918,
     0.9166666939854622, 59, 15115.0},
    {"sample_01/Eb015vi.c3d", 449, 3, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_01/Eb015vr.c3d", 0, 0, 248.58334350585938, 226.83334350585938, 37.41666793823242,
     1.3333333730697632, 62, 15888.0},
    {"sample_01/Eb015vr.c3d", 0, 25, -18.0, 183.1666717529297, 947.4166870117188, 2.083333395421505,
     53, 13593.0},
    {"sample_01/Eb015vr.c3d", 0, 3, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_01/Eb015vr.c3d", 225, 0, 231.58334350585938, 820.9166870117188, 37.41666793823242,
     1.7500000521540642, 30, 7701.0},
    {"sample_01/Eb015vr.c3d", 225, 25, 22.916667938232422, 1038.8333740234375, 942.75,
     0.833333358168602, 45, 11530.0},
    {"sample_01/Eb015vr.c3d", 449, 0, 324.5833435058594, 2248.0, 33.75, 1.1666667014360428, 38,
     9742.0},
    {"sample_01/Eb015vr.c3d", 449, 24, 106.33333587646484, 2125.83349609375, 936.5833740234375,
     0.9166666939854622, 59, 15115.0},
    {"sample_01/Eb015vr.c3d", 449, 3, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_01/Eb015si.c3d", 0, 0, 248.58334074169397, 226.83334009349346, 37.41666778177023,
     1.3333333730697632, 62, 15888.0},
    {"sample_01/Eb015si.c3d", 0, 25, -18.000000536441803, 183.16667212545872, 947.4166949018836,
     2.083333395421505, 53, 13593.0},
    {"sample_01/Eb015si.c3d", 0, 3, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_01/Eb015si.c3d", 225, 0, 231.5833402350545, 820.9166911318898, 37.41666778177023,
     1.7500000521540642, 30, 7701.0},
    {"sample_01/Eb015si.c3d", 225, 25, 22.916667349636555, 1038.8333642929792, 942.7500280961394,
     0.833333358168602, 45, 11530.0},
    {"sample_01/Eb015si.c3d", 449, 0, 324.5833430066705, 2248.0000669956207, 33.75000100582838,
     1.1666667014360428, 38, 9742.0},
    {"sample_01/Eb015si.c3d", 449, 24, 106.33333650231361, 2125.8333966881037, 936.5833612456918,
     0.9166666939854622, 59, 15115.0},
    {"sample_01/Eb015si.c3d", 449, 3, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_01/Eb015pr.c3d", 0, 0, 248.58334350585938, 226.83334350585938, 37.41666793823242,
     1.3333333730697632, 62, 15888.0},
    {"sample_01/Eb015pr.c3d", 0, 25, -18.0, 183.1666717529297, 947.4166870117188, 2.083333395421505,
     53, 13593.0},
    {"sample_01/Eb015pr.c3d", 0, 3, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_01/Eb015pr.c3d", 225, 0, 231.58334350585938, 820.9166870117188, 37.41666793823242,
     1.7500000521540642, 30, 7701.0},
    {"sample_01/Eb015pr.c3d", 225, 25, 22.916667938232422, 1038.8333740234375, 942.75,
     0.833333358168602, 45, 11530.0},
    {"sample_01/Eb015pr.c3d", 449, 0, 324.5833435058594, 2248.0, 33.75, 1.1666667014360428, 38,
     9742.0},
    {"sample_01/Eb015pr.c3d", 449, 24, 106.33333587646484, 2125.83349609375, 936.5833740234375,
     0.9166666939854622, 59, 15115.0},
    {"sample_01/Eb015pr.c3d", 449, 3, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_02/sgi_real.c3d", 0, 3, 406.5889892578125, -259.8120422363281, 424.02227783203125,
     1.124727487564087, 33, 8452.0},
    {"sample_02/sgi_real.c3d", 0, 34, -51.737464904785156, -112.19156646728516, 971.4833374023438,
     0.5623637437820435, 24, 6146.0},
    {"sample_02/sgi_real.c3d", 0, 0, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_02/sgi_real.c3d", 44, 0, 365.53643798828125, 918.90234375, 71.70137786865234,
     3.3741824626922607, 53, 13580.0},
    {"sample_02/sgi_real.c3d", 44, 35, -59.610557556152344, 1048.5272216796875, 975.7011108398438,
     1.4059093594551086, 46, 11781.0},
    {"sample_02/sgi_real.c3d", 88, 1, 312.9554138183594, 2244.9560546875, 105.16201782226562,
     2.5306368470191956, 30, 7689.0},
    {"sample_02/sgi_real.c3d", 88, 35, -26.431095123291016, 2280.385009765625, 984.1365356445312,
     3.3741824626922607, 47, 12044.0},
    {"sample_02/sgi_real.c3d", 88, 0, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_02/pc_int.c3d", 0, 3, 406.5889867544174, -259.8120496273041, 424.02226281166077,
     1.124727487564087, 33, 8452.0},
    {"sample_02/pc_int.c3d", 0, 34, -51.737464427948, -112.19156688451767, 971.4833673834801,
     0.5623637437820435, 24, 6146.0},
    {"sample_02/pc_int.c3d", 0, 0, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_02/pc_int.c3d", 44, 0, 365.53643345832825, 918.902357339859, 71.70137733221054,
     3.3741824626922607, 53, 13580.0},
    {"sample_02/pc_int.c3d", 44, 35, -59.610556840896606, 1048.52720028162, 975.7010954618454,
     1.4059093594551086, 46, 11781.0},
    {"sample_02/pc_int.c3d", 88, 1, 312.9554234147072, 2244.9560651779175, 105.16202008724213,
     2.5306368470191956, 30, 7689.0},
    {"sample_02/pc_int.c3d", 88, 35, -26.431095957756042, 2280.384981036186, 984.136551618576,
     3.3741824626922607, 47, 12044.0},
    {"sample_02/pc_int.c3d", 88, 0, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_03/gait-pig.c3d", 0, 0, -208.49962458014488, 431.73613362014294, 454.2235276848078,
     0.0, 0, 0.0},
    {"sample_03/gait-pig.c3d", 0, 76, 94.20689843595028, 539.5882954448462, 79.68833819031715, 0.0,
     0, 0.0},
    {"sample_03/gait-pig.c3d", 0, 29, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_03/gait-pig.c3d", 71, 0, 1461.4622899889946, 475.07349014282227, 445.927207544446, 0.0,
     0, 0.0},
    {"sample_03/gait-pig.c3d", 71, 76, 1532.52682171762, 580.851571932435, 6.222240105271339, 0.0,
     0, 0.0},
    {"sample_03/gait-pig.c3d", 141, 1, 3286.4343966543674, 848.7353827804327, 454.8785003274679,
     0.0, 0, 0.0},
    {"sample_03/gait-pig.c3d", 141, 28, 0.0, 0.0, 0.0, 0.0, 0, 0.0},
    {"sample_03/gait-pig.c3d", 141, 0, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_03/gait-pig-nz.c3d", 0, 0, 1153.6998291015625, 409.1566467285156, 446.4978332519531,
     24.2000003606081, 95, 24562.0},
    {"sample_03/gait-pig-nz.c3d", 0, 84, 0.04322570562362671, -0.007491433061659336,
     -0.0003425129980314523, 0.0, 0, 0.0},
    {"sample_03/gait-pig-nz.c3d", 0, 4, NAN, NAN, NAN, -1.0, 0, 65535.0},
    {"sample_03/gait-pig-nz.c3d", 150, 0, 12.501727104187012, 409.666748046875, 448.41802978515625,
     24.50000036507845, 31, 8181.0},
    {"sample_03/gait-pig-nz.c3d", 150, 84, 0.14104469120502472, -0.04221528768539429,
     -0.00022458525199908763, 0.0, 0, 0.0},
    {"sample_03/gait-pig-nz.c3d", 150, 4, NAN, NAN, NAN, -1.0, 0, 65535.0},
    {"sample_03/gait-pig-nz.c3d", 300, 0, -1268.5538330078125, 421.3735046386719, 472.1182861328125,
     24.100000359117985, 15, 4081.0},
    {"sample_03/gait-pig-nz.c3d", 300, 84, -0.38871243596076965, 0.00959356501698494,
     0.005138100124895573, 0.0, 0, 0.0},
    {"sample_03/gait-pig-nz.c3d", 300, 4, NAN, NAN, NAN, -1.0, 0, 65535.0},
    {"sample_07/16bitanalog.c3d", 0, 0, NAN, NAN, NAN, -1.0, 0, 65535.0},
    {"sample_07/16bitanalog.c3d", 118, 0, NAN, NAN, NAN, -1.0, 0, 65535.0},
    {"sample_07/16bitanalog.c3d", 236, 0, NAN, NAN, NAN, -1.0, 0, 65535.0},
    {"sample_08/TESTDPI.c3d", 0, 0, 248.58334074169397, 226.83334009349346, 37.41666778177023,
     1.3333333730697632, 62, 15888.0},
    {"sample_08/TESTDPI.c3d", 0, 25, -18.000000536441803, 183.16667212545872, 947.4166949018836,
     2.083333395421505, 53, 13593.0},
    {"sample_08/TESTDPI.c3d", 0, 3, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_08/TESTDPI.c3d", 225, 0, 231.5833402350545, 820.9166911318898, 37.41666778177023,
     1.7500000521540642, 30, 7701.0},
    {"sample_08/TESTDPI.c3d", 225, 25, 22.916667349636555, 1038.8333642929792, 942.7500280961394,
     0.833333358168602, 45, 11530.0},
    {"sample_08/TESTDPI.c3d", 449, 0, 324.5833430066705, 2248.0000669956207, 33.75000100582838,
     1.1666667014360428, 38, 9742.0},
    {"sample_08/TESTDPI.c3d", 449, 24, 106.33333650231361, 2125.8333966881037, 936.5833612456918,
     0.9166666939854622, 59, 15115.0},
    {"sample_08/TESTDPI.c3d", 449, 3, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_13/Dance1.c3d", 0, 0, 1727.398681640625, -379.9154357910156, -246.8321075439453, 1.0,
     0, 1.0},
    {"sample_13/Dance1.c3d", 0, 39, 1465.7352294921875, -357.64361572265625, -173.80201721191406,
     1.0, 0, 1.0},
    {"sample_13/Dance1.c3d", 249, 0, 1761.2916259765625, -435.64111328125, -102.06231689453125, 1.0,
     0, 1.0},
    {"sample_13/Dance1.c3d", 249, 39, 1480.15869140625, -318.8125305175781, -120.52264404296875,
     1.0, 0, 1.0},
    {"sample_13/Dance1.c3d", 497, 0, 1520.983154296875, -78.06078338623047, 46.78803253173828, 1.0,
     0, 1.0},
    {"sample_13/Dance1.c3d", 497, 39, 1229.3448486328125, -53.311771392822266, 143.10279846191406,
     1.0, 0, 1.0},
    {"sample_20/phasespace_sample.c3d", 0, 0, 160.5208740234375, -135.20828247070312,
     1296.68017578125, 1.0, 0, 1.0},
    {"sample_20/phasespace_sample.c3d", 0, 38, 179.5556640625, 187.85865783691406,
     1573.608154296875, 1.0, 0, 1.0},
    {"sample_20/phasespace_sample.c3d", 0, 39, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_20/phasespace_sample.c3d", 350, 0, 143.2887420654297, -56.45542907714844,
     1281.8095703125, 1.0, 0, 1.0},
    {"sample_20/phasespace_sample.c3d", 350, 38, 132.18954467773438, 218.37026977539062, 1581.75,
     1.0, 0, 1.0},
    {"sample_20/phasespace_sample.c3d", 350, 39, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_20/phasespace_sample.c3d", 700, 0, -18.30483627319336, -86.86441040039062,
     1315.820068359375, 1.0, 0, 1.0},
    {"sample_20/phasespace_sample.c3d", 700, 38, -139.8730010986328, 153.89036560058594,
     1640.5157470703125, 1.0, 0, 1.0},
    {"sample_20/phasespace_sample.c3d", 700, 39, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_25/analogfpscale04i.c3d", 0, 0, 546.6000081449747, -321.5000047907233,
     968.2000144273043, 0.0, 0, 0.0},
    {"sample_25/analogfpscale04i.c3d", 0, 15, 739.0000110119581, -415.30000618845224,
     39.90000059455633, 0.0, 0, 0.0},
    {"sample_25/analogfpscale04i.c3d", 0, 16, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_25/analogfpscale04i.c3d", 198, 0, 565.6000084280968, 284.9000042453408,
     969.700014449656, 0.0, 0, 0.0},
    {"sample_25/analogfpscale04i.c3d", 198, 15, 751.800011202693, 306.70000457018614,
     44.00000065565109, 0.0, 0, 0.0},
    {"sample_25/analogfpscale04i.c3d", 198, 16, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_25/analogfpscale04i.c3d", 396, 0, 578.5000086203218, 1742.3000259622931,
     946.400014102459, 0.0, 0, 0.0},
    {"sample_25/analogfpscale04i.c3d", 396, 15, 774.8000115454197, 1490.1000222042203,
     35.200000524520874, 0.0, 0, 0.0},
    {"sample_25/analogfpscale04i.c3d", 396, 16, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_27/kyowadengyo.c3d", 0, 0, -244.70949484035373, -1461.054816685617, 1319.739857569337,
     2.2915939316153526, 52, 13354.0},
    {"sample_27/kyowadengyo.c3d", 0, 10, 96.79256273061037, -1517.580800332129, 89.53584861382842,
     2.891773294657469, 47, 12085.0},
    {"sample_27/kyowadengyo.c3d", 76, 0, -220.9205673597753, 61.87303615361452, 1294.0958302393556,
     1.9096616096794605, 61, 15651.0},
    {"sample_27/kyowadengyo.c3d", 76, 10, 119.10832268372178, 455.5906983092427, 70.98485011979938,
     2.2915939316153526, 15, 3882.0},
    {"sample_27/kyowadengyo.c3d", 151, 0, -161.23000161722302, 1560.0844115875661,
     1301.2434208355844, 1.4731675274670124, 13, 3355.0},
    {"sample_27/kyowadengyo.c3d", 151, 10, 141.4240826368332, 1745.9763288497925,
     31.045641597360373, 0.9275499247014523, 3, 785.0},
    {"sample_27/kyowadengyo.c3d", 151, 2, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_33/bigparlove.c3d", 0, 0, -1440.8167724609375, 417.3456726074219, 1135.3995361328125,
     0.0, 0, 0.0},
    {"sample_33/bigparlove.c3d", 0, 156, 1.8814463320637742e-09, -1.4140201162748944e-11,
     1.8389582912003988e-10, 0.0, 0, 0.0},
    {"sample_33/bigparlove.c3d", 0, 157, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_33/bigparlove.c3d", 161, 0, -1438.8631591796875, 418.2253112792969, 1135.61865234375,
     0.0, 0, 0.0},
    {"sample_33/bigparlove.c3d", 161, 204, 37.42317199707031, 2.4258856773376465,
     -0.006291411817073822, 0.0, 0, 0.0},
    {"sample_33/bigparlove.c3d", 322, 0, -1439.1527099609375, 417.5411376953125, 1135.7650146484375,
     0.0, 0, 0.0},
    {"sample_33/bigparlove.c3d", 322, 156, 1.8845172089498874e-09, -9.450472522598563e-12,
     1.8762338904743103e-10, 0.0, 0, 0.0},
    {"sample_33/bigparlove.c3d", 322, 157, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_34/AlbertoREAL.c3d", 0, 0, 96.28357335925102, -73.52004483342171, 903.4659902751446,
     0.0, 0, 0.0},
    {"sample_34/AlbertoREAL.c3d", 0, 63, 243.32366302609444, -232.24951401352882,
     0.6152305006980896, 0.0, 0, 0.0},
    {"sample_34/AlbertoREAL.c3d", 2460, 0, 93.20742085576057, -65.2144330739975, 903.7736055254936,
     0.0, 0, 0.0},
    {"sample_34/AlbertoREAL.c3d", 2460, 63, 253.78258153796196, -223.94390225410461,
     0.6152305006980896, 0.0, 0, 0.0},
    {"sample_34/AlbertoREAL.c3d", 4920, 0, -99.05211061239243, -9853.224083930254,
     900.6974530220032, 0.0, 0, 0.0},
    {"sample_34/AlbertoREAL.c3d", 4920, 63, -205.17937198281288, -9646.199020445347,
     3.9989982545375824, 0.0, 0, 0.0},
    {"sample_10/TYPE-4.C3D", 0, 3, -1392.1880457550287, -15.348268449306488, 597.7483244985342, 0.0,
     34, 8704.0},
    {"sample_10/TYPE-4.C3D", 0, 7, -1414.2094743996859, 72.40378811955452, 110.10714322328568,
     3.837067112326622, 42, 10775.0},
    {"sample_10/TYPE-4.C3D", 0, 0, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_10/TYPE-4.C3D", 99, 0, 884.1937258839607, 196.52456775307655, 853.8308469951153,
     0.33365800976753235, 49, 12546.0},
    {"sample_10/TYPE-4.C3D", 99, 12, 721.2017881125212, 304.12927590310574, 141.97148315608501,
     2.836093083024025, 30, 7697.0},
    {"sample_10/TYPE-4.C3D", 198, 3, 3274.186049848795, 78.07597428560257, 523.5094173252583, 0.0,
     0, 0.0},
    {"sample_10/TYPE-4.C3D", 198, 0, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_06/MACsample.c3d", 0, 0, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_06/MACsample.c3d", 90, 0, 476.21029174514115, 34.93975180760026, 566.1446097455919,
     0.7108580823987722, 46, 11809.0},
    {"sample_06/MACsample.c3d", 90, 24, 563.2150127999485, 198.71714576147497, 375.8285140488297,
     0.3015761561691761, 42, 10766.0},
    {"sample_06/MACsample.c3d", 90, 25, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_06/MACsample.c3d", 179, 0, NAN, NAN, NAN, -1.0, 0, -1.0},
    {"sample_24/MotionMonitorC3D.c3d", 0, 0, 0.026056410744786263, 1.8521865606307983,
     -0.7268311977386475, 1.0, 0, 1.0},
    {"sample_24/MotionMonitorC3D.c3d", 0, 7, 0.007139049470424652, 0.45306509733200073,
     -0.74068683385849, 1.0, 0, 1.0},
    {"sample_24/MotionMonitorC3D.c3d", 420, 0, -0.07576636970043182, 1.5879769325256348,
     -0.18435338139533997, 1.0, 0, 1.0},
    {"sample_24/MotionMonitorC3D.c3d", 420, 7, -0.03386888653039932, 0.18201148509979248,
     -0.0056825969368219376, 1.0, 0, 1.0},
    {"sample_24/MotionMonitorC3D.c3d", 839, 0, -0.058950383216142654, 1.476584553718567,
     0.07185450196266174, 1.0, 0, 1.0},
    {"sample_24/MotionMonitorC3D.c3d", 839, 7, -0.032705798745155334, 0.09104086458683014,
     -0.0540456622838974, 1.0, 0, 1.0},
};

typedef struct analog_spot {
    const char *file;
    uint64_t sample;
    uint32_t channel;
    double raw, physical;
} analog_spot;

static const analog_spot analog_spots[] = {
    {"sample_01/Eb015vi.c3d", 0, 0, 2110.0, -26.660000443458557},
    {"sample_01/Eb015vi.c3d", 0, 8, 2074.0, -11.492000043392181},
    {"sample_01/Eb015vi.c3d", 0, 15, 1827.0, -110.5},
    {"sample_01/Eb015vi.c3d", 901, 0, 2108.0, -25.800000429153442},
    {"sample_01/Eb015vi.c3d", 901, 8, 2072.0, -10.608000040054321},
    {"sample_01/Eb015vi.c3d", 901, 15, 1967.0, -40.5},
    {"sample_01/Eb015vi.c3d", 1799, 0, 2108.0, -25.800000429153442},
    {"sample_01/Eb015vi.c3d", 1799, 8, 2072.0, -10.608000040054321},
    {"sample_01/Eb015vi.c3d", 1799, 15, 2000.0, -24.0},
    {"sample_01/Eb015vr.c3d", 0, 0, 2110.0, -26.660000443458557},
    {"sample_01/Eb015vr.c3d", 0, 8, 2074.0, -11.492000043392181},
    {"sample_01/Eb015vr.c3d", 0, 15, 1827.0, -110.5},
    {"sample_01/Eb015vr.c3d", 901, 0, 2108.0, -25.800000429153442},
    {"sample_01/Eb015vr.c3d", 901, 8, 2072.0, -10.608000040054321},
    {"sample_01/Eb015vr.c3d", 901, 15, 1967.0, -40.5},
    {"sample_01/Eb015vr.c3d", 1799, 0, 2108.0, -25.800000429153442},
    {"sample_01/Eb015vr.c3d", 1799, 8, 2072.0, -10.608000040054321},
    {"sample_01/Eb015vr.c3d", 1799, 15, 2000.0, -24.0},
    {"sample_01/Eb015si.c3d", 0, 0, 2110.0, -26.660000443458557},
    {"sample_01/Eb015si.c3d", 0, 8, 2074.0, -11.492000043392181},
    {"sample_01/Eb015si.c3d", 0, 15, 1827.0, -110.5},
    {"sample_01/Eb015si.c3d", 901, 0, 2108.0, -25.800000429153442},
    {"sample_01/Eb015si.c3d", 901, 8, 2072.0, -10.608000040054321},
    {"sample_01/Eb015si.c3d", 901, 15, 1967.0, -40.5},
    {"sample_01/Eb015si.c3d", 1799, 0, 2108.0, -25.800000429153442},
    {"sample_01/Eb015si.c3d", 1799, 8, 2072.0, -10.608000040054321},
    {"sample_01/Eb015si.c3d", 1799, 15, 2000.0, -24.0},
    {"sample_01/Eb015pr.c3d", 0, 0, 2110.0, -26.660000443458557},
    {"sample_01/Eb015pr.c3d", 0, 8, 2074.0, -11.492000043392181},
    {"sample_01/Eb015pr.c3d", 0, 15, 1827.0, -110.5},
    {"sample_01/Eb015pr.c3d", 901, 0, 2108.0, -25.800000429153442},
    {"sample_01/Eb015pr.c3d", 901, 8, 2072.0, -10.608000040054321},
    {"sample_01/Eb015pr.c3d", 901, 15, 1967.0, -40.5},
    {"sample_01/Eb015pr.c3d", 1799, 0, 2108.0, -25.800000429153442},
    {"sample_01/Eb015pr.c3d", 1799, 8, 2072.0, -10.608000040054321},
    {"sample_01/Eb015pr.c3d", 1799, 15, 2000.0, -24.0},
    {"sample_02/sgi_real.c3d", 0, 0, 2066.0, -7.740000128746033},
    {"sample_02/sgi_real.c3d", 0, 8, 2088.0, -17.680000066757202},
    {"sample_02/sgi_real.c3d", 0, 15, 1809.0, -119.5},
    {"sample_02/sgi_real.c3d", 179, 0, 1973.0, 32.2500005364418},
    {"sample_02/sgi_real.c3d", 179, 8, 2108.0, -26.520000100135803},
    {"sample_02/sgi_real.c3d", 179, 15, 2068.0, 10.0},
    {"sample_02/sgi_real.c3d", 355, 0, 2062.0, -6.020000100135803},
    {"sample_02/sgi_real.c3d", 355, 8, 2087.0, -17.238000065088272},
    {"sample_02/sgi_real.c3d", 355, 15, 2025.0, -11.5},
    {"sample_02/pc_int.c3d", 0, 0, 2066.0, -7.740000128746033},
    {"sample_02/pc_int.c3d", 0, 8, 2088.0, -17.680000066757202},
    {"sample_02/pc_int.c3d", 0, 15, 1809.0, -119.5},
    {"sample_02/pc_int.c3d", 179, 0, 1973.0, 32.2500005364418},
    {"sample_02/pc_int.c3d", 179, 8, 2108.0, -26.520000100135803},
    {"sample_02/pc_int.c3d", 179, 15, 2068.0, 10.0},
    {"sample_02/pc_int.c3d", 355, 0, 2062.0, -6.020000100135803},
    {"sample_02/pc_int.c3d", 355, 8, 2087.0, -17.238000065088272},
    {"sample_02/pc_int.c3d", 355, 15, 2025.0, -11.5},
    {"sample_03/gait-pig.c3d", 0, 0, 2032.0, -0.07807999849319458},
    {"sample_03/gait-pig.c3d", 0, 15, 2048.0, 0.0},
    {"sample_03/gait-pig.c3d", 0, 29, 2057.0, -96.06298877115478},
    {"sample_03/gait-pig.c3d", 1137, 0, 1982.0, -0.32207999378442764},
    {"sample_03/gait-pig.c3d", 1137, 15, 2048.0, 0.0},
    {"sample_03/gait-pig.c3d", 1137, 29, 2134.0, -7492.913124150073},
    {"sample_03/gait-pig.c3d", 2271, 0, 1979.0, -0.3367199935019016},
    {"sample_03/gait-pig.c3d", 2271, 15, 2048.0, 0.0},
    {"sample_03/gait-pig.c3d", 2271, 29, 2057.0, -96.06298877115478},
    {"sample_03/gait-pig-nz.c3d", 0, 0, 2331.0, 3.0768001079559326},
    {"sample_03/gait-pig-nz.c3d", 0, 9, 2060.0, -361.6000061035156},
    {"sample_03/gait-pig-nz.c3d", 0, 17, 2075.0, 143.9204978942871},
    {"sample_03/gait-pig-nz.c3d", 2258, 0, 2402.0, -10.576500371098518},
    {"sample_03/gait-pig-nz.c3d", 2258, 9, 1937.0, 10757.60018157959},
    {"sample_03/gait-pig-nz.c3d", 2258, 17, 2158.0, -3837.8799438476562},
    {"sample_03/gait-pig-nz.c3d", 4514, 0, 2343.0, 0.7692000269889832},
    {"sample_03/gait-pig-nz.c3d", 4514, 9, 2054.0, 180.8000030517578},
    {"sample_03/gait-pig-nz.c3d", 4514, 17, 2080.0, -95.9469985961914},
    {"sample_07/16bitanalog.c3d", 0, 0, 32789.0, -0.25475999340415},
    {"sample_07/16bitanalog.c3d", 0, 20, 34015.0, 0.19042983278632164},
    {"sample_07/16bitanalog.c3d", 0, 39, 32754.0, -0.0039672881830483675},
    {"sample_07/16bitanalog.c3d", 1186, 0, 32785.0, -0.20843999460339546},
    {"sample_07/16bitanalog.c3d", 1186, 20, 34030.0, 0.19271865289192647},
    {"sample_07/16bitanalog.c3d", 1186, 39, 32759.0, -0.0024414081126451492},
    {"sample_07/16bitanalog.c3d", 2369, 0, 32789.0, -0.25475999340415},
    {"sample_07/16bitanalog.c3d", 2369, 20, 34002.0, 0.18844618869479746},
    {"sample_07/16bitanalog.c3d", 2369, 39, 32754.0, -0.0039672881830483675},
    {"sample_08/TESTDPI.c3d", 0, 0, 2110.0, -26.660000443458557},
    {"sample_08/TESTDPI.c3d", 0, 8, 2074.0, -11.492000043392181},
    {"sample_08/TESTDPI.c3d", 0, 15, 1827.0, -110.5},
    {"sample_08/TESTDPI.c3d", 901, 0, 2108.0, -25.800000429153442},
    {"sample_08/TESTDPI.c3d", 901, 8, 2072.0, -10.608000040054321},
    {"sample_08/TESTDPI.c3d", 901, 15, 1967.0, -40.5},
    {"sample_08/TESTDPI.c3d", 1799, 0, 2108.0, -25.800000429153442},
    {"sample_08/TESTDPI.c3d", 1799, 8, 2072.0, -10.608000040054321},
    {"sample_08/TESTDPI.c3d", 1799, 15, 2000.0, -24.0},
    {"sample_13/Dance1.c3d", 0, 0, -0.9164403080940247, 0.9164403080940247},
    {"sample_13/Dance1.c3d", 0, 4, -0.2545243799686432, 0.2545243799686432},
    {"sample_13/Dance1.c3d", 0, 7, -0.9433881640434265, 0.9433881640434265},
    {"sample_13/Dance1.c3d", 250, 0, -0.2464064508676529, 0.2464064508676529},
    {"sample_13/Dance1.c3d", 250, 4, -0.269569993019104, 0.269569993019104},
    {"sample_13/Dance1.c3d", 250, 7, -0.6214178800582886, 0.6214178800582886},
    {"sample_13/Dance1.c3d", 497, 0, -0.4344309866428375, 0.4344309866428375},
    {"sample_13/Dance1.c3d", 497, 4, -0.23587755858898163, 0.23587755858898163},
    {"sample_13/Dance1.c3d", 497, 7, -0.9232764840126038, 0.9232764840126038},
    {"sample_27/kyowadengyo.c3d", 0, 0, 2050.0, 0.597429022192955},
    {"sample_27/kyowadengyo.c3d", 0, 12, 2046.0, 0.48218798637390137},
    {"sample_27/kyowadengyo.c3d", 0, 23, 2046.0, 0.47826099395751953},
    {"sample_27/kyowadengyo.c3d", 77, 0, 2054.0, 1.3940010517835617},
    {"sample_27/kyowadengyo.c3d", 77, 12, 2045.0, 0.9643759727478027},
    {"sample_27/kyowadengyo.c3d", 77, 23, 2046.0, 0.47826099395751953},
    {"sample_27/kyowadengyo.c3d", 151, 0, 2052.0, 0.9957150369882584},
    {"sample_27/kyowadengyo.c3d", 151, 12, 2046.0, 0.48218798637390137},
    {"sample_27/kyowadengyo.c3d", 151, 23, 2046.0, 0.47826099395751953},
    {"sample_35/Mega Electronics Isokinetic EMG Angle Torque Sample File.c3d", 0, 0, 0.0, 0.0},
    {"sample_35/Mega Electronics Isokinetic EMG Angle Torque Sample File.c3d", 0, 2, 0.0, 0.0},
    {"sample_35/Mega Electronics Isokinetic EMG Angle Torque Sample File.c3d", 0, 3, 0.0, 0.0},
    {"sample_35/Mega Electronics Isokinetic EMG Angle Torque Sample File.c3d", 18126, 0,
     698.5836181640625, 698.5836181640625},
    {"sample_35/Mega Electronics Isokinetic EMG Angle Torque Sample File.c3d", 18126, 2,
     9.770000457763672, 9.770000457763672},
    {"sample_35/Mega Electronics Isokinetic EMG Angle Torque Sample File.c3d", 18126, 3,
     85.12069702148438, 85.12069702148438},
    {"sample_35/Mega Electronics Isokinetic EMG Angle Torque Sample File.c3d", 36249, 0,
     95.26139831542969, 95.26139831542969},
    {"sample_35/Mega Electronics Isokinetic EMG Angle Torque Sample File.c3d", 36249, 2,
     72.10260009765625, 72.10260009765625},
    {"sample_35/Mega Electronics Isokinetic EMG Angle Torque Sample File.c3d", 36249, 3,
     -51.28390121459961, -51.28390121459961},
    {"sample_10/TYPE-4.C3D", 0, 0, 2047.0, -0.0},
    {"sample_10/TYPE-4.C3D", 0, 3, 2047.0, -0.0},
    {"sample_10/TYPE-4.C3D", 0, 5, 2047.0, -0.0},
    {"sample_10/TYPE-4.C3D", 1991, 0, 2046.0, 0.06110300123691559},
    {"sample_10/TYPE-4.C3D", 1991, 3, 2046.0, 0.06110300123691559},
    {"sample_10/TYPE-4.C3D", 1991, 5, 2045.0, 0.12220600247383118},
    {"sample_10/TYPE-4.C3D", 3979, 0, 2046.0, 0.06110300123691559},
    {"sample_10/TYPE-4.C3D", 3979, 3, 2046.0, 0.06110300123691559},
    {"sample_10/TYPE-4.C3D", 3979, 5, 2046.0, 0.06110300123691559},
    {"sample_06/MACsample.c3d", 0, 0, -3.0, -3.0},
    {"sample_06/MACsample.c3d", 0, 8, 951.0, 951.0},
    {"sample_06/MACsample.c3d", 0, 15, -17.0, -17.0},
    {"sample_06/MACsample.c3d", 1531, 0, -2.0, -2.0},
    {"sample_06/MACsample.c3d", 1531, 8, 14.0, 14.0},
    {"sample_06/MACsample.c3d", 1531, 15, 29.0, 29.0},
    {"sample_06/MACsample.c3d", 3059, 0, -2.0, -2.0},
    {"sample_06/MACsample.c3d", 3059, 8, 58.0, 58.0},
    {"sample_06/MACsample.c3d", 3059, 15, 255.0, 255.0},
    {"sample_24/MotionMonitorC3D.c3d", 0, 0, -11.0, -0.005371093830035534},
    {"sample_24/MotionMonitorC3D.c3d", 0, 8, 1.0, 0.0048828125},
    {"sample_24/MotionMonitorC3D.c3d", 0, 15, -2048.0, -10.0},
    {"sample_24/MotionMonitorC3D.c3d", 2941, 0, 29.59183692932129, 0.014449139340954112},
    {"sample_24/MotionMonitorC3D.c3d", 2941, 8, 25.0, 0.1220703125},
    {"sample_24/MotionMonitorC3D.c3d", 2941, 15, -2048.0, -10.0},
    {"sample_24/MotionMonitorC3D.c3d", 5879, 0, 11.428571701049805, 0.005580357359057028},
    {"sample_24/MotionMonitorC3D.c3d", 5879, 8, 92.53060913085938, 0.4518096148967743},
    {"sample_24/MotionMonitorC3D.c3d", 5879, 15, -2048.0, -10.0},
    {"sample_33/bigparlove.c3d", 0, 21, -1980.07861328125, -1980.07861328125},
    {"sample_33/bigparlove.c3d", 1504, 22, 9534.052734375, 9534.052734375},
    {"sample_33/bigparlove.c3d", 800, 23, 2924.3330078125, 2924.3330078125},
    {"sample_25/analogfpscale04i.c3d", 2130, 2, -638.0, -638.0},
    {"sample_25/analogfpscale04i.c3d", 2059, 3, -31755.0, -31755.0},
    {"sample_25/analogfpscale04i.c3d", 2201, 5, -8350.0, -8350.0},
    {"sample_25/analogfpscale04.c3d", 2130, 2, -638.986083984375, -638.986083984375},
    {"sample_25/analogfpscale04.c3d", 1562, 3, -47943.18359375, -47943.18359375},
    {"sample_25/analogfpscale04.c3d", 2201, 5, -8350.3994140625, -8350.3994140625},
    {"sample_22/BKINtechnologies.c3d", 2929, 0, 401.8411560058594, 401.8411560058594},
    {"sample_22/BKINtechnologies.c3d", 4444, 3, 359.6416320800781, 359.6416320800781},
    {"sample_22/BKINtechnologies.c3d", 3030, 8, -54.787628173828125, -54.787628173828125},
};

/* Float tolerance for values computed from int16 x float scale: the
 * library may round the product differently by an ulp or two. */
static double prod_tol(double v, c3d_storage storage)
{
    return storage == C3D_STORAGE_INT ? 2.5e-7 * fabs(v) : 0.0;
}

static void check_point_spot(corpus_ctx *cx, c3d_file *f, const c3d_info *in, const point_spot *s)
{
    char what[96];
    if (!CX_CHECK(cx, s->frame < in->frames && s->point < in->points,
                  "spot frame %u point %u outside %u x %u", s->frame, s->point, in->frames,
                  in->points))
        return;
    const float *xyz = c3d_points(f), *res = c3d_residuals(f), *w4 = c3d_point_word4(f);
    const uint8_t *cam = c3d_cameras(f);
    if (!CX_CHECK(cx, xyz && res && w4 && cam, "point arrays missing")) return;
    size_t i = (size_t)s->frame * in->points + s->point;
    const double exp[3] = {s->x, s->y, s->z};
    for (int k = 0; k < 3; k++) {
        snprintf(what, sizeof what, "frame %u point %u %c", s->frame, s->point, "xyz"[k]);
        CX_NEAR(cx, what, xyz[3 * i + (size_t)k], exp[k], prod_tol(exp[k], in->storage));
    }
    snprintf(what, sizeof what, "frame %u point %u residual", s->frame, s->point);
    CX_NEAR(cx, what, res[i], s->residual, s->residual < 0 ? 0.0 : 2.5e-7 * fabs(s->residual));
    snprintf(what, sizeof what, "frame %u point %u camera mask", s->frame, s->point);
    CX_EQ_U(cx, what, cam[i], s->mask);
    snprintf(what, sizeof what, "frame %u point %u fourth word", s->frame, s->point);
    CX_NEAR(cx, what, w4[i], s->word4, 0.0);

    /* the copy-out API agrees with the arrays */
    float cxyz[3] = {0, 0, 0}, cres = 0;
    uint32_t p = s->point;
    if (CX_CHECK(cx, c3d_copy_points(f, s->frame, 1, &p, 1, cxyz, &cres) == C3D_OK,
                 "c3d_copy_points(frame %u, point %u)", s->frame, s->point)) {
        CX_CHECK(cx,
                 memcmp(cxyz, &xyz[3 * i], sizeof cxyz) == 0 &&
                     memcmp(&cres, &res[i], sizeof cres) == 0,
                 "c3d_copy_points(frame %u, point %u) differs from c3d_points/c3d_residuals",
                 s->frame, s->point);
    }
}

void corpus_test_spot_points(corpus_ctx *cx)
{
    const size_t n = sizeof point_spots / sizeof point_spots[0];
    for (size_t i = 0; i < n;) {
        const char *file = point_spots[i].file;
        size_t j = i;
        while (j < n && strcmp(point_spots[j].file, file) == 0) j++;
        corpus_set_file(cx, file);
        c3d_file *f = corpus_open(cx, file, 0);
        c3d_info in;
        if (f != NULL && CX_CHECK(cx, c3d_file_info(f, &in) == C3D_OK, "c3d_file_info"))
            for (size_t k = i; k < j; k++) check_point_spot(cx, f, &in, &point_spots[k]);
        c3d_close(f);
        i = j;
    }
}

static void check_analog_spot(corpus_ctx *cx, c3d_file *f, const c3d_info *in, const analog_spot *s)
{
    char what[96];
    uint64_t ns = c3d_analog_samples(f);
    if (!CX_CHECK(cx, s->sample < ns && s->channel < in->analog_channels,
                  "spot sample %llu channel %u outside %llu x %u", (unsigned long long)s->sample,
                  s->channel, (unsigned long long)ns, in->analog_channels))
        return;
    const float *raw = c3d_analog_raw(f);
    const double *phys = c3d_analog_physical(f);
    if (!CX_CHECK(cx, raw && phys, "analog arrays missing")) return;
    size_t i = (size_t)s->sample * in->analog_channels + s->channel;
    snprintf(what, sizeof what, "sample %llu channel %u raw", (unsigned long long)s->sample,
             s->channel);
    CX_NEAR(cx, what, raw[i], s->raw, 0.0);
    snprintf(what, sizeof what, "sample %llu channel %u physical", (unsigned long long)s->sample,
             s->channel);
    CX_NEAR(cx, what, phys[i], s->physical, 1e-12 * fabs(s->physical));

    float craw = 0;
    double cphys = 0;
    uint32_t ch = s->channel;
    if (CX_CHECK(cx,
                 c3d_copy_analog_raw(f, s->sample, 1, &ch, 1, &craw) == C3D_OK &&
                     c3d_copy_analog_physical(f, s->sample, 1, &ch, 1, &cphys) == C3D_OK,
                 "c3d_copy_analog_* (sample %llu, channel %u)", (unsigned long long)s->sample,
                 s->channel))
        CX_CHECK(cx, craw == raw[i] && cphys == phys[i],
                 "c3d_copy_analog_* (sample %llu, channel %u) differs from the arrays",
                 (unsigned long long)s->sample, s->channel);
}

void corpus_test_spot_analog(corpus_ctx *cx)
{
    const size_t n = sizeof analog_spots / sizeof analog_spots[0];
    for (size_t i = 0; i < n;) {
        const char *file = analog_spots[i].file;
        size_t j = i;
        while (j < n && strcmp(analog_spots[j].file, file) == 0) j++;
        corpus_set_file(cx, file);
        c3d_file *f = corpus_open(cx, file, 0);
        c3d_info in;
        if (f != NULL && CX_CHECK(cx, c3d_file_info(f, &in) == C3D_OK, "c3d_file_info"))
            for (size_t k = i; k < j; k++) check_analog_spot(cx, f, &in, &analog_spots[k]);
        c3d_close(f);
        i = j;
    }

    /* sample_07: 16-bit data stored as floats 0..65535 with ANALOG:OFFSET
     * 32767 (channels 1-32, 40) and -32768 = bit pattern 0x8000 (channels
     * 33-39).  The file has no ANALOG:FORMAT, but every offset sits at
     * 16-bit mid-scale, so the library takes the data as offset binary and
     * reads the offsets unsigned.  Raw samples of channel 33 are pinned, and the scaling
     * triple of channels 1 and 33 [Python: ANALOG:OFFSET, ANALOG:SCALE]. */
    const char *f07 = "sample_07/16bitanalog.c3d";
    corpus_set_file(cx, f07);
    c3d_file *f = corpus_open(cx, f07, 0);
    if (f != NULL) {
        c3d_channel_scaling sc;
        memset(&sc, 0, sizeof sc);
        if (CX_CHECK(cx, c3d_analog_scaling(f, 0, &sc) == C3D_OK, "scaling channel 0")) {
            CX_NEAR(cx, "channel 0 offset", sc.offset, 32767.0, 0.0);
            CX_NEAR(cx, "channel 0 scale", sc.scale, (double)-0.011579999700188637f, 0.0);
            CX_NEAR(cx, "channel 0 gen_scale", sc.gen_scale, 1.0, 0.0);
        }
        if (CX_CHECK(cx, c3d_analog_scaling(f, 32, &sc) == C3D_OK, "scaling channel 32")) {
            /* stored int16 -32768 = 0x8000, read unsigned for offset-binary data */
            CX_NEAR(cx, "channel 32 offset (offset binary inferred)", sc.offset, 32768.0, 0.0);
            CX_NEAR(cx, "channel 32 scale", sc.scale, 1.0, 0.0);
        }
        const float *raw = c3d_analog_raw(f);
        if (CX_CHECK(cx, raw != NULL, "analog raw missing")) {
            CX_NEAR(cx, "sample 0 channel 32 raw", raw[32], 32734.0, 0.0);
            CX_NEAR(cx, "sample 0 channel 34 raw", raw[34], 32768.0, 0.0);
            CX_NEAR(cx, "sample 0 channel 16 raw", raw[16], 21572.0, 0.0);
        }
        CX_CHECK(cx, c3d_analog_scaling(f, 40, &sc) != C3D_OK,
                 "scaling of channel 40 (of 40) accepted");
        c3d_close(f);
    }
}
