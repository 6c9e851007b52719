-- The training runs of a training database (`tracer train --db`): one per
-- database in normal use; `tracer report training` refuses any other count.
SELECT training_run_id, name
FROM v_training_run
ORDER BY training_run_id;
