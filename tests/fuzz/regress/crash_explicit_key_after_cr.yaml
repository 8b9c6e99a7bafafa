studescription: >-
  Reus: 0, infraspitudy:ߋ
? -ss:		|		|e -30:	|		>| 20}gggggg ew k -30:	|		>| ggggggggk
nob pseed_ "1:

:n a f:	|		>| ggggggg model-30:	|		|e 0, sstudy:ߋ
0, sst 0, sst$udy:ߋ
1, sstudy:ߋ


