// bench_common.c: the helpers of tests/common that do not use Criterion, compiled into the
// benchmark here (build/bench is linked from tests/bench/*.c and the library alone).
#include "../common/fixtures_core.c"
#include "../common/ref_lp.c"
#include "../common/ref_posture.c"
#include "../common/ref_qp.c"
