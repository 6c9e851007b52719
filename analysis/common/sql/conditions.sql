-- The experiment's conditions in spec order, with what each stands for
-- (role: fixed | balanced | anchor:motion | anchor:stability |
-- anchor:energy, NULL for none), its physical preference η and the bounds
-- its Strategy commands Θ within ({"v_x_mps": [lower, upper], ...}, NULL
-- when the Strategy cannot say).
-- Parameter :experiment_id = experiment id (experiments.sql lists them).
SELECT name,
       role,
       eta_m, eta_s, eta_e,
       theta_bounds_json
FROM v_condition
WHERE experiment_id = :experiment_id
ORDER BY condition_id;
