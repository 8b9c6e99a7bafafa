# Three case ftsho re e.yml 
? - nymstudylimite: a
n: t
subjecga:y: t

mts: t
c:
? - n[ockpit:
  tilt_deg:	: 10, to: 30}
sampling: {methlhme:0_a_deg: [-1]
storse venlo}pe
: 