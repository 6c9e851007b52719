-- Per (condition, context) of one experiment: the condition's physical
-- preference η and the NMPC's solves over every stored episode (v_solver):
-- how many there were and how many did not converge or fell back.
-- Parameter :experiment_id = experiment id (experiments.sql lists them).
SELECT s.condition,
       s.context,
       k.eta_m, k.eta_s, k.eta_e,
       sum(s.n_solves) AS n_solves,
       sum(s.n_not_converged) AS n_not_converged,
       sum(s.n_fallbacks) AS n_fallbacks
FROM v_solver s
JOIN v_condition k ON k.experiment_id = s.experiment_id AND k.name = s.condition
WHERE s.experiment_id = :experiment_id
GROUP BY s.condition, s.context
ORDER BY s.condition, s.context;
